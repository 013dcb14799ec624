// Issue 12 item 11: GET /v1/shapes/{hash}/plans lists a shape's plans across every cell it was
// planned for; each listed plan says what it was planned for (planned_for: settings hash, robot,
// layout, part set) and the list filters by it. Real daemon binary, real socket, real SQLite.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "somaplan/api/sha256.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/input/io.h"
#include "somaplan/plan/plan_json.h"
#include "support.h"

namespace somaplan::test {
namespace {

json job_done(uint16_t port, const json& request) {
  const auto r = post_json(port, "/v1/jobs", request);
  EXPECT_TRUE(r.status == 202 || r.status == 200) << r.status << " " << r.body;
  return wait_for_job(port, r.body_json()["id"], 60);
}

json list(uint16_t port, const std::string& hash, const std::string& query = "") {
  const auto r = http(port, "GET", "/v1/shapes/" + hash + "/plans?limit=500" + query);
  EXPECT_EQ(r.status, 200) << r.body;
  return r.body_json();
}

std::vector<std::string> ids_of(const json& answer) {
  std::vector<std::string> out;
  for (const json& p : answer["plans"]) out.push_back(p["id"]);
  return out;
}

// docs/api.md's definition of the settings hash, written out again from the plan as served:
// {robot without its search budgets, parts by name, presentations by part}, cells normalised.
std::string settings_hash_by_the_doc(const json& plan) {
  json robot = plan["robot"];
  robot.erase("solution_budget_s");
  robot.erase("job_deadline_s");
  auto norm = [](const json& cells) {
    return cells_to_json(normalize(cells_from_json(cells, "")));
  };
  json parts = json::array(), presentations = json::array();
  for (const json& p : plan["parts"])
    parts.push_back({{"name", p["name"]}, {"cells", norm(p["cells"])}});
  for (const json& s : plan["steps"])
    presentations.push_back(
        {{"part", s["part"]}, {"location", s["location"]}, {"cells", norm(s["presented"])}});
  std::sort(parts.begin(), parts.end(), [](auto& a, auto& b) { return a["name"] < b["name"]; });
  std::sort(presentations.begin(), presentations.end(),
            [](auto& a, auto& b) { return a["part"] < b["part"]; });
  return api::sha256_hex(
      json{{"robot", robot}, {"parts", parts}, {"presentations", presentations}}.dump());
}

class ShapePlans : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ =
        std::make_unique<Daemon>(dir_.path + "/data", std::vector<std::string>{"--workers", "1"});
    ASSERT_NE(daemon_->port, 0);
    port_ = daemon_->port;
    const json options = {{"best_k", 3}};
    cubit_25_ = job_done(port_, {{"figure", "cube"}, {"options", options}});
    cubit_30_ =
        job_done(port_, {{"figure", "cube"}, {"robot", {{"cubit_mm", 30}}}, {"options", options}});
    ASSERT_EQ(cubit_25_["state"], "succeeded");
    ASSERT_EQ(cubit_30_["state"], "succeeded");
    ASSERT_GE(cubit_25_["plans"].size(), 2u);
    ASSERT_GE(cubit_30_["plans"].size(), 2u);
    hash_ = cubit_25_["shape_hash"];
    ASSERT_EQ(cubit_30_["shape_hash"], hash_);
  }

  TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
  uint16_t port_ = 0;
  json cubit_25_, cubit_30_;
  std::string hash_;
};

TEST_F(ShapePlans, EachPlanSaysWhatItWasPlannedFor) {
  const json all = list(port_, hash_);
  ASSERT_EQ(all["plans"].size(), cubit_25_["plans"].size() + cubit_30_["plans"].size());
  std::map<std::string, std::set<std::string>> hashes_by_job;
  for (const json& p : all["plans"]) {
    const json& pf = p["planned_for"];
    ASSERT_TRUE(pf.is_object()) << p.dump();
    const json plan = http(port_, "GET", "/v1/plans/" + p["id"].get<std::string>()).body_json();
    EXPECT_EQ(pf["settings_hash"], settings_hash_by_the_doc(plan)) << p["id"];
    json robot = plan["robot"];
    robot.erase("solution_budget_s");
    robot.erase("job_deadline_s");
    EXPECT_EQ(pf["robot_hash"], api::sha256_hex(json{{"robot", robot}}.dump()));
    EXPECT_EQ(pf["robot"], plan["robot"]);
    const double cubit = p["job_id"] == cubit_30_["id"] ? 30 : RobotSettings{}.cubit_mm;
    EXPECT_EQ(pf["robot"]["cubit_mm"], cubit);
    const std::string brief = p["job_id"] == cubit_30_["id"] ? "cubit 30 mm, " : "cubit 25.4 mm, ";
    EXPECT_EQ(pf["robot_brief"].get<std::string>().rfind(brief, 0), 0u) << pf["robot_brief"];
    EXPECT_EQ(pf["parts"]["puzzle"], "soma");
    EXPECT_EQ(pf["parts"]["count"], 7);
    EXPECT_EQ(pf["layout"]["origin"], "defaults");
    EXPECT_EQ(pf["layout"]["presentations"].size(), 7u);
    hashes_by_job[p["job_id"].get<std::string>()].insert(pf["settings_hash"].get<std::string>());
  }
  // One cell per job, a different one for each cubit.
  ASSERT_EQ(hashes_by_job.size(), 2u);
  for (const auto& [job, hashes] : hashes_by_job) EXPECT_EQ(hashes.size(), 1u) << job;
  EXPECT_NE(*hashes_by_job[cubit_25_["id"].get<std::string>()].begin(),
            *hashes_by_job[cubit_30_["id"].get<std::string>()].begin());
}

TEST_F(ShapePlans, FiltersNarrowTheListToOneCell) {
  const json plans_30 = cubit_30_["plans"], plans_25 = cubit_25_["plans"];
  EXPECT_EQ(ids_of(list(port_, hash_, "&cubit_mm=30")), plans_30.get<std::vector<std::string>>());
  EXPECT_EQ(ids_of(list(port_, hash_, "&cubit_mm=25.4")), plans_25.get<std::vector<std::string>>());
  EXPECT_TRUE(list(port_, hash_, "&cubit_mm=31")["plans"].empty());
  const json first_30 = list(port_, hash_, "&cubit_mm=30")["plans"][0]["planned_for"];
  for (const std::string& q : {"&settings_hash=" + first_30["settings_hash"].get<std::string>(),
                               "&robot_hash=" + first_30["robot_hash"].get<std::string>()})
    EXPECT_EQ(ids_of(list(port_, hash_, q)), plans_30.get<std::vector<std::string>>()) << q;
  EXPECT_EQ(list(port_, hash_, "&puzzle=soma")["plans"].size(), plans_25.size() + plans_30.size());
  EXPECT_TRUE(list(port_, hash_, "&puzzle=none")["plans"].empty());
  EXPECT_TRUE(list(port_, hash_, "&presentations=advice")["plans"].empty());
  EXPECT_EQ(ids_of(list(port_, hash_, "&presentations=defaults&cubit_mm=30")),
            plans_30.get<std::vector<std::string>>());
}

// A filtered list pages like the whole one: limit=1 walks the 30 mm plans in order, skipping the
// 25.4 mm plans stored before them.
TEST_F(ShapePlans, FilteredListPages) {
  std::vector<std::string> walked;
  std::string cursor;
  for (int i = 0; i < 20; ++i) {
    const auto r = http(port_, "GET",
                        "/v1/shapes/" + hash_ + "/plans?limit=1&cubit_mm=30" +
                            (cursor.empty() ? "" : "&cursor=" + cursor));
    ASSERT_EQ(r.status, 200) << r.body;
    const json b = r.body_json();
    for (const auto& id : ids_of(b)) walked.push_back(id);
    if (!b["next_cursor"].is_string()) break;
    cursor = b["next_cursor"];
  }
  EXPECT_EQ(walked, cubit_30_["plans"].get<std::vector<std::string>>());
}

// A moved copy of the cube answered from the cache is in its own frame but for the same cell:
// the same settings hash as the plans it came from.
TEST_F(ShapePlans, MovedCopyKeepsTheCellsSettingsHash) {
  const json moved = job_done(port_, {{"shape", {{"cells", cube_cells(4, 7)}}},
                                      {"robot", {{"cubit_mm", 30}}},
                                      {"options", {{"best_k", 3}}}});
  ASSERT_EQ(moved["state"], "succeeded");
  ASSERT_EQ(moved["source_job"], cubit_30_["id"]);
  const json all = list(port_, hash_);
  std::map<std::string, std::set<std::string>> by_job;
  for (const json& p : all["plans"])
    by_job[p["job_id"].get<std::string>()].insert(
        p["planned_for"]["settings_hash"].get<std::string>());
  EXPECT_EQ(by_job[moved["id"].get<std::string>()], by_job[cubit_30_["id"].get<std::string>()]);
  EXPECT_EQ(list(port_, hash_, "&cubit_mm=30")["plans"].size(),
            cubit_30_["plans"].size() + moved["plans"].size());
}

TEST_F(ShapePlans, BadAndUnknownFiltersAnswer400NamingThem) {
  const std::pair<std::string, std::string> cases[] = {
      {"cubit_mm=-1", "cubit_mm"},
      {"cubit_mm=30mm", "cubit_mm"},
      {"settings_hash=abc", "settings_hash"},
      {"robot_hash=" + std::string(64, 'G'), "robot_hash"},
      {"presentations=mine", "presentations"},
      {"puzzle=", "puzzle"},
      {"cubit=30", "cubit"},
  };
  for (const auto& [query, where] : cases) {
    const auto r = http(port_, "GET", "/v1/shapes/" + hash_ + "/plans?" + query);
    EXPECT_EQ(r.status, 400) << query << ": " << r.body;
    EXPECT_EQ(r.body_json()["where"], where) << query << ": " << r.body;
  }
}

}  // namespace
}  // namespace somaplan::test
