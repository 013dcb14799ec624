// "layout": "advise" through the real HTTP API: the engine plans with the advised layout, keeps
// it with its plans and says which parts moved; a no_plan job with the defaults says whether
// advice would help.
#include <gtest/gtest.h>

#include "somaplan/check/check.h"
#include "somaplan/plan/plan_json.h"
#include "support.h"

namespace somaplan::test {
namespace {

TEST(AdviceApi, AnAdvisedJobPlansWithTheAdvisedLayoutAndSaysWhatMoved) {
  TestServer s;
  auto r = post_json(s.port, "/v1/jobs", {{"figure", "arch"}, {"layout", "advise"}});
  ASSERT_EQ(r.status, 202) << r.body;
  const json done = wait_for_job(s.port, r.body_json()["id"], 60);
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  const json& advice = done["outcome"]["advice"];
  EXPECT_EQ(advice["status"], "advised") << done.dump();
  EXPECT_EQ(advice["moved"], json::array({"zed"}));
  const Layout layout = layout_from_json(advice["layout"]);
  auto plan = http(s.port, "GET", "/v1/plans/" + done["plans"][0].get<std::string>());
  ASSERT_EQ(plan.status, 200) << plan.body;
  const Plan p = plan_from_json(plan.body_json());
  EXPECT_FALSE(check_plan(p).has_value());
  EXPECT_EQ(p.origin.presentations, Origin::advice);
  for (const Step& st : p.steps)  // the plan presents the parts as advised
    for (const Presentation& pr : layout)
      if (pr.part == st.part) {
        EXPECT_EQ(st.presented, pr.cells) << st.part;
      }
  // The same figure with the default layout: no plan, and the outcome says advice would help.
  auto d = post_json(s.port, "/v1/jobs", {{"figure", "arch"}});
  const json dflt = wait_for_job(s.port, d.body_json()["id"], 60);
  ASSERT_EQ(dflt["state"], "no_plan") << dflt.dump();
  EXPECT_EQ(dflt["outcome"]["advice"]["would_help"], true) << dflt.dump();
  EXPECT_EQ(dflt["outcome"]["advice"]["asked"], false);
  EXPECT_EQ(dflt["outcome"]["advice"]["moved"], json::array({"zed"}));
}

TEST(AdviceApi, NoLayoutHelpsAndBadLayoutStrings) {
  TestServer s;
  auto r = post_json(s.port, "/v1/jobs", {{"figure", "dog"}, {"layout", "advise"}});
  ASSERT_EQ(r.status, 202) << r.body;
  const json done = wait_for_job(s.port, r.body_json()["id"], 60);
  ASSERT_EQ(done["state"], "no_plan") << done.dump();
  EXPECT_EQ(done["outcome"]["advice"]["status"], "impossible");
  EXPECT_NE(done["outcome"]["advice"]["reason"].get<std::string>().find("support"),
            std::string::npos);
  auto bad = post_json(s.port, "/v1/jobs", {{"figure", "arch"}, {"layout", "advice"}});
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_NE(bad.body.find("layout"), std::string::npos) << bad.body;
}

}  // namespace
}  // namespace somaplan::test
