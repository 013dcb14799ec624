// The plan and census subcommands, run as the real binary.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "process.h"

#include "somaplan/check/check.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan {
namespace {

// The last run's stderr, for failure messages.
std::string g_last_stderr;

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  const testing::Result res = testing::run(testing::command("somaplan", args));
  g_last_stderr = res.err;
  return {res.status, res.out};
}

std::string last_stderr() {
  return g_last_stderr;
}

TEST(Cli, PlanJsonIsACheckedPlan) {
  CliRun r = run("plan --shape cube --first --json");
  ASSERT_EQ(r.status, 0) << last_stderr();
  Plan plan = plan_from_json(nlohmann::json::parse(r.out));
  EXPECT_EQ(plan.steps.size(), 7u);
  auto v = check_plan(plan);
  EXPECT_FALSE(v.has_value()) << to_string(*v);
}

TEST(Cli, PlanWritesTheVal2ModuleOfTheCheckedPlan) {
  const std::string out = "/tmp/somaplan_asm_cli." + std::to_string(getpid()) + ".v2";
  CliRun r = run("plan --shape cube --json --val2 " + out);
  ASSERT_EQ(r.status, 0) << last_stderr();
  const Plan plan = plan_from_json(nlohmann::json::parse(r.out));
  std::ifstream in(out, std::ios::binary);
  const std::string v2(std::istreambuf_iterator<char>(in), {});
  std::remove(out.c_str());
  ASSERT_FALSE(v2.empty());
  EXPECT_EQ(v2.rfind(".PROGRAM plan()", 0), 0u);
  EXPECT_EQ(v2.back(), '\x1a');  // the module form ends with SUB
  // One placing block per step, in the plan's order.
  size_t at = 0;
  for (const Step& s : plan.steps) {
    at = v2.find("; ----- The placing of " + s.part + " -----", at);
    ASSERT_NE(at, std::string::npos) << s.part;
  }
  r = run("plan --shape cube --val2");
  EXPECT_EQ(r.status, 2);
  // CLI11's message names the option and what is missing (its file name).
  EXPECT_NE(last_stderr().find("--val2: 1 required TEXT missing"), std::string::npos)
      << last_stderr();
}

TEST(Cli, PlanTextNamesEveryPart) {
  CliRun r = run("plan --shape tower --first");
  ASSERT_EQ(r.status, 0) << last_stderr();
  for (const char* part : {"vee", "ell", "tee", "zed", "fork3", "left", "right"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part;
  EXPECT_NE(r.out.find("pads x"), std::string::npos);
}

TEST(Cli, CensusJson) {
  CliRun r = run("census --shape diabolical --json");
  ASSERT_EQ(r.status, 0) << last_stderr();
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fixed_solutions"], 624);
  for (const char* key : {"put_graspable_no_push", "put_graspable_with_push", "pad_cycle",
                          "assemblable", "failures", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["assemblable"].size(), 3u);
  EXPECT_EQ(j["failures"]["pad_cycle"].get<int>() + j["failures"]["none"].get<int>() +
                j["failures"]["path"].get<int>() + j["failures"]["support"].get<int>() +
                j["failures"]["finger_clearance"].get<int>() +
                j["failures"]["gripper_clearance"].get<int>() +
                j["failures"]["regrasp_impossible"].get<int>(),
            624);
}

TEST(Cli, BadInputIsExitTwoWithAMessage) {
  CliRun r = run("plan --shape no_such_figure");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(last_stderr().find("no_such_figure"), std::string::npos);
  r = run("census --shape cube --bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(last_stderr().find("--bogus"), std::string::npos);
  r = run("plan --shape cube --best 0");
  EXPECT_EQ(r.status, 2);
  r = run("plan --shape-file /nonexistent/file");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(last_stderr().find("/nonexistent/file"), std::string::npos);
}

TEST(Cli, LayoutAndRobotFiles) {
  std::string dir = "/tmp/somaplan_asm_cli." + std::to_string(getpid());
  {
    std::ofstream robot(dir + ".robot.json");
    robot << R"({"max_manipulations": 1})";
    // The zed standing on end: unstable (RULES.md 6).
    std::ofstream layout(dir + ".layout.json");
    layout << R"([{"part":"vee","location":"b2","cells":[[0,0,0],[1,0,0],[0,0,1]]},
      {"part":"ell","location":"b3","cells":[[0,0,0],[1,0,0],[2,0,0],[0,0,1]]},
      {"part":"tee","location":"b5","cells":[[0,0,0],[1,0,0],[2,0,0],[1,0,1]]},
      {"part":"zed","location":"b6","cells":[[0,0,0],[0,0,1],[1,0,1],[1,0,2]]},
      {"part":"fork3","location":"b4","cells":[[0,0,0],[1,0,0],[0,1,0],[0,0,1]]},
      {"part":"left","location":"b1","cells":[[0,0,0],[1,0,0],[0,1,0],[1,0,1]]},
      {"part":"right","location":"b7","cells":[[0,0,0],[1,0,0],[0,1,0],[0,1,1]]}])";
  }
  CliRun r = run("census --shape cube --json --robot " + dir + ".robot.json");
  ASSERT_EQ(r.status, 0) << last_stderr();
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["assemblable"], nlohmann::json::array({0, 4064}));
  r = run("plan --shape cube --layout " + dir + ".layout.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(last_stderr().find("zed"), std::string::npos) << last_stderr();
  EXPECT_NE(last_stderr().find("stable"), std::string::npos) << last_stderr();
}

TEST(Cli, NoPlanIsExitOne) {
  CliRun r = run("plan --shape pyramid --no-boredom");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(last_stderr().find("no plan"), std::string::npos);
}

}  // namespace
}  // namespace somaplan
