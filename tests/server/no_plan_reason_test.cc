// Issue 12 item 13: a target that falls apart into pieces is refused (not_connected, as
// docs/api.md shows), and every job without a plan says why in words as well as counters.
#include <gtest/gtest.h>

#include "somaplan/api/views.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/input/library.h"
#include "support.h"

namespace somaplan::test {
namespace {

TEST(NoPlanReason, ADisconnectedTargetIsRefusedNamingACellApart) {
  TestServer s;
  // The cube's volume (so the volume check passes) in two pieces: 26 cells and one apart.
  json cells = json::array();
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (!(x == 2 && y == 2 && z == 2)) cells.push_back({x, y, z});
  cells.push_back({9, 9, 0});
  const auto r = post_json(s.port, "/v1/jobs", {{"shape", {{"cells", cells}}}});
  ASSERT_EQ(r.status, 400) << r.body.substr(0, 300);
  const json b = r.body_json();
  EXPECT_EQ(b["error"]["code"], "not_connected") << r.body;
  EXPECT_EQ(b["error"]["details"]["where"], "shape.cells") << r.body;
  EXPECT_NE(b["error"]["message"].get<std::string>().find("(9,9,0)"), std::string::npos) << r.body;
  // Nothing was queued.
  EXPECT_EQ(http(s.port, "GET", "/v1/stats").body_json()["jobs"]["queued"], 0);
}

TEST(NoPlanReason, EveryShippedFigureIsConnectedSoNoneIsRefused) {
  for (const Figure& f : figures()) EXPECT_TRUE(face_connected(f.shape.cells)) << f.name;
}

std::string reason_of(const json& job) {
  return job["outcome"].is_object() ? job["outcome"].value("reason", "") : "";
}

TEST(NoPlanReason, EachNoPlanSaysWhyInWords) {
  TestServer s;
  // Without the last-part push every cube solution fails finger clearance in every order.
  const auto a =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"allow_last_push", false}}}});
  // Without any regrasp no placement of some part is reachable: no solution is left.
  const auto b =
      post_json(s.port, "/v1/jobs", {{"figure", "cube"}, {"robot", {{"max_manipulations", 0}}}});
  ASSERT_EQ(a.status, 202) << a.body;
  ASSERT_EQ(b.status, 202) << b.body;
  const json clearance = wait_for_job(s.port, a.body_json()["id"]);
  ASSERT_EQ(clearance["state"], "no_plan") << clearance.dump();
  const std::string why = reason_of(clearance);
  EXPECT_NE(why.find("support/finger/gripper clearance fails for every order"), std::string::npos)
      << why;
  EXPECT_NE(why.find(std::to_string(clearance["outcome"]["solutions_examined"].get<uint64_t>())),
            std::string::npos)
      << "the words carry the counts: " << why;
  const json unreachable = wait_for_job(s.port, b.body_json()["id"]);
  ASSERT_EQ(unreachable["state"], "no_plan") << unreachable.dump();
  EXPECT_NE(reason_of(unreachable).find("every solution needs an orientation no regrasp reaches"),
            std::string::npos)
      << unreachable.dump();
  // A job with its plan has no reason to give.
  const auto ok = post_json(s.port, "/v1/jobs", {{"figure", "cube"}});
  EXPECT_EQ(reason_of(wait_for_job(s.port, ok.body_json()["id"])), "");
}

TEST(NoPlanReason, SolutionsTheStricterReadingsRefusedAreNamedWithTheirCounts) {
  // A no-plan outcome where the rules' stages left 3 solutions assemblable and the planner's
  // readings stricter than RULES.md refused them all (counted in failures as well, pad_cycle).
  // Unsigned, as the stored outcome reads back from its JSON text.
  const json outcome = {
      {"solutions_examined", 10u},
      {"failures", {{"finger_clearance", 7u}, {"pad_cycle", 1u}, {"support", 2u}}},
      {"stricter_refused",
       {{"padded_conflict", 1u}, {"unsettled_push", 1u}, {"unstable_closing", 1u}}}};
  const std::string why = api::no_plan_reason(outcome);
  EXPECT_NE(why.find("3 solutions legal by RULES.md alone were refused by the planner's stricter "
                     "readings (padded_conflict 1, unsettled_push 1, unstable_closing 1)"),
            std::string::npos)
      << why;
  // Without such refusals the words do not mention them.
  json plain = outcome;
  plain["stricter_refused"] = {
      {"padded_conflict", 0u}, {"unsettled_push", 0u}, {"unstable_closing", 0u}};
  EXPECT_EQ(api::no_plan_reason(plain).find("stricter"), std::string::npos)
      << api::no_plan_reason(plain);
  plain.erase("stricter_refused");
  EXPECT_EQ(api::no_plan_reason(plain).find("stricter"), std::string::npos);
}

}  // namespace
}  // namespace somaplan::test
