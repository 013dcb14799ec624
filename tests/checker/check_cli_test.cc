// `somaplan check`, run as the real binary on plan files written to a temporary directory.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "plans.h"
#include "process.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan {
namespace {

struct CliRun {
  int status = -1;
  std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  testing::SpawnOptions both;
  both.merge_stderr = true;
  const testing::Result res =
      testing::run(testing::command("somaplan", "check " + args), std::chrono::seconds(30), both);
  return {res.status, res.out};
}

std::string write_file(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CheckCli, ValidPlanPrintsOk) {
  const std::string path = write_file("valid.json", plan_to_json(testplans::plan_push()).dump(2));
  const CliRun r = run(path);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "OK\n");
}

TEST(CheckCli, BrokenPlanPrintsTheFirstBrokenRule) {
  Plan p = testplans::plan_push();
  p.steps[1].push.reset();
  const std::string path = write_file("broken.json", plan_to_json(p).dump());
  CliRun r = run(path);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out.rfind("rule 4.3 (fingers): step 1 (d2): finger cell", 0), 0u) << r.out;
  r = run(path + " --json");
  EXPECT_EQ(r.status, 1) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["violation"]["rule"], "4.3 fingers");
  EXPECT_EQ(j["violation"]["step"], 1);
}

TEST(CheckCli, AnArrayOfPlansGetsOneVerdictEach) {
  Plan broken = testplans::plan_tilted_get();
  broken.steps[1].pad_x = 0;
  nlohmann::json a =
      nlohmann::json::array({plan_to_json(testplans::plan_push()), plan_to_json(broken)});
  CliRun r = run(write_file("array.json", a.dump()));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out,
            "[0] OK\n[1] rule 7 (pads): step 1 (domino): pad offsets (0,0) but the rule gives "
            "(1,0)\n");
  a[1]["steps"][0].erase("final");
  r = run(write_file("array-malformed.json", a.dump()));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("[1].steps[0].final: missing key"), std::string::npos) << r.out;
  r = run(write_file("array-empty.json", "[]"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no plans"), std::string::npos) << r.out;
}

TEST(CheckCli, MalformedPlanIsAnInputError) {
  nlohmann::json j = plan_to_json(testplans::plan_tilted_get());
  j["steps"][0]["manipulations"][0]["put_tilt"] = 45;
  CliRun r = run(write_file("malformed.json", j.dump()));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("steps[0].manipulations[0].put_tilt"), std::string::npos) << r.out;
  r = run(write_file("syntax.json", "{\"format\": "));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("syntax.json"), std::string::npos) << r.out;
  r = run(::testing::TempDir() + "/no-such-plan.json");
  EXPECT_EQ(r.status, 2) << r.out;
  r = run("");
  EXPECT_EQ(r.status, 2) << r.out;
}

// A file that cannot be read, a folder among them (it opens on Linux and reads as nothing),
// is said to be unreadable, naming it, not reported as a JSON syntax error.
TEST(CheckCli, UnreadablePlanFileIsNamed) {
  const std::string absent = ::testing::TempDir() + "/no-such-plan.json";
  CliRun r = run(absent);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(absent + ": cannot read the plan file"), std::string::npos) << r.out;
  const std::string folder = ::testing::TempDir();
  r = run(folder);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(folder + ": cannot read the plan file"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace somaplan
