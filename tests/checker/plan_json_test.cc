// The plan's JSON form: round trips, and one malformed document per kind of defect with the
// JSON path the error must name.
#include "somaplan/plan/plan_json.h"

#include <gtest/gtest.h>

#include <functional>

#include "plans.h"
#include "somaplan/core/errors.h"

namespace somaplan {
namespace {

using nlohmann::json;
using namespace testplans;

TEST(PlanJson, RoundTripsEveryHandBuiltPlan) {
  for (const Plan& p : {plan_push(), plan_tilted_get(), plan_tilted_puts(), plan_standing_last()}) {
    const json j = plan_to_json(p);
    EXPECT_EQ(plan_to_json(plan_from_json(j)), j);
    // Through text too, as the CLI and the daemon see it.
    EXPECT_EQ(plan_to_json(plan_from_json(json::parse(j.dump()))), j);
  }
}

TEST(PlanJson, WritesTheDocumentedForm) {
  Plan p = plan_push();
  p.stats.solution_index = 17;
  const json j = plan_to_json(p);
  EXPECT_EQ(j["format"], "somaplan-plan/1");
  EXPECT_EQ(j["target"]["name"], "square");
  EXPECT_EQ(j["centre"], json::parse("[0,0,0]"));
  const json& s = j["steps"][1];
  EXPECT_EQ(s["acquisition"], "pick");
  EXPECT_EQ(s["acquire_grasp"], json::parse(R"({"cubie":[0,0,0],"axis":"y"})"));
  EXPECT_EQ(s["push"], json::parse(R"({"axis":"y","direction":1,"displaced":[[0,2,0],[1,2,0]]})"));
  EXPECT_EQ(s["pad"], json::parse("[0,1]"));
  EXPECT_TRUE(j["steps"][0]["push"].is_null());
  EXPECT_EQ(j["stats"]["solution_index"], 17);
  const json b = plan_to_json(plan_tilted_get());
  const json& m = b["steps"][0]["manipulations"][0];
  EXPECT_EQ(m["put_tilt"], 0);
  EXPECT_EQ(m["get_tilt"], 90);
  EXPECT_EQ(m["table"], json::parse("[[0,0,0],[1,0,0],[0,0,1]]"));
}

TEST(PlanJson, AbsentPushAndStatsAreAllowed) {
  json j = plan_to_json(plan_tilted_get());
  j["steps"][0].erase("push");
  j.erase("stats");
  const Plan p = plan_from_json(j);
  EXPECT_FALSE(p.steps[0].push.has_value());
  EXPECT_EQ(p.stats.manipulations, 0);
}

TEST(PlanJson, AnUnnamedTargetRoundTrips) {
  // shape_to_json leaves an empty name out; reading must accept what writing produces.
  Plan plan = plan_tilted_get();
  plan.target.name.clear();
  const json j = plan_to_json(plan);
  EXPECT_FALSE(j["target"].contains("name"));
  EXPECT_EQ(plan_from_json(j).target.name, "");
  EXPECT_EQ(plan_to_json(plan_from_json(j)), j);
}

// Applies `mutate` to a valid plan's JSON and expects an InputError at `where`.
void expect_error(const std::function<void(json&)>& mutate, const std::string& where,
                  const std::string& code) {
  json j = plan_to_json(plan_tilted_get());
  mutate(j);
  try {
    plan_from_json(j);
    ADD_FAILURE() << "no error for " << where;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_EQ(e.code(), code) << e.what();
  }
}

TEST(PlanJson, MalformedFieldsNameTheirPath) {
  expect_error([](json& j) { j = json::array(); }, "", "wrong_type");
  expect_error([](json& j) { j["format"] = "somaplan-plan/2"; }, "format", "bad_format");
  expect_error([](json& j) { j.erase("format"); }, "format", "missing_key");
  expect_error([](json& j) { j["colour"] = "red"; }, "colour", "unknown_key");
  expect_error([](json& j) { j["target"].erase("cells"); }, "target.cells", "missing_key");
  expect_error([](json& j) { j["target"]["cells"] = json::array(); }, "target.cells",
               "empty_cells");
  expect_error([](json& j) { j["parts"][1]["name"] = 3; }, "parts[1].name", "wrong_type");
  expect_error([](json& j) { j["centre"] = json::parse("[1,0]"); }, "centre", "wrong_type");
  expect_error([](json& j) { j["steps"] = json::object(); }, "steps", "wrong_type");
  expect_error([](json& j) { j["steps"][1].erase("put_grasp"); }, "steps[1].put_grasp",
               "missing_key");
  expect_error([](json& j) { j["steps"][0]["speed"] = 1; }, "steps[0].speed", "unknown_key");
  expect_error([](json& j) { j["steps"][0]["acquisition"] = "grab"; }, "steps[0].acquisition",
               "bad_value");
  expect_error([](json& j) { j["steps"][0]["acquire_grasp"]["axis"] = "z"; },
               "steps[0].acquire_grasp.axis", "bad_value");
  expect_error([](json& j) { j["steps"][0]["manipulations"][0]["put_tilt"] = 45; },
               "steps[0].manipulations[0].put_tilt", "bad_value");
  expect_error([](json& j) { j["steps"][0]["manipulations"][0]["get_tilt"] = 90.0; },
               "steps[0].manipulations[0].get_tilt", "not_integer");
  expect_error([](json& j) { j["steps"][0]["manipulations"][0].erase("table"); },
               "steps[0].manipulations[0].table", "missing_key");
  expect_error([](json& j) { j["steps"][0]["final"][1][0] = 1.5; }, "steps[0].final[1][0]",
               "not_integer");
  expect_error([](json& j) { j["steps"][0]["final"][1] = json::parse("[1,2]"); },
               "steps[0].final[1]", "cell_arity");
  expect_error([](json& j) { j["steps"][0]["final"][1] = j["steps"][0]["final"][0]; },
               "steps[0].final[1]", "duplicate_cell");
  expect_error([](json& j) { j["steps"][0]["put_grasp"]["cubie"][2] = "0"; },
               "steps[0].put_grasp.cubie[2]", "wrong_type");
  expect_error(
      [](json& j) {
        j["steps"][1]["push"] = json::parse(R"({"axis":"x","direction":2,
                 "displaced":[[3,0,0],[3,1,0]]})");
      },
      "steps[1].push.direction", "bad_value");
  expect_error([](json& j) { j["steps"][1]["pad"] = json::parse("[-1,0]"); }, "steps[1].pad[0]",
               "out_of_range");
  expect_error([](json& j) { j["steps"][1]["pad"] = json::parse("[0]"); }, "steps[1].pad",
               "wrong_type");
  expect_error([](json& j) { j["robot"]["speed"] = 3; }, "robot.speed", "unknown_key");
  expect_error([](json& j) { j["robot"]["cubit_mm"] = "big"; }, "robot.cubit_mm", "wrong_type");
  expect_error([](json& j) { j["robot"]["cubit_mm"] = 0; }, "robot.cubit_mm", "out_of_range");
  expect_error([](json& j) { j["robot"]["allow_tilt"] = 1; }, "robot.allow_tilt", "wrong_type");
  expect_error([](json& j) { j["robot"]["max_manipulations"] = -1; }, "robot.max_manipulations",
               "out_of_range");
  expect_error([](json& j) { j["stats"]["pushes"] = "none"; }, "stats.pushes", "wrong_type");
}

TEST(RobotJson, MissingKeysTakeTheirDefaults) {
  const RobotSettings d;
  const RobotSettings r = robot_from_json(json::parse(R"({"max_manipulations": 1})"));
  EXPECT_EQ(r.max_manipulations, 1);
  EXPECT_EQ(r.cubit_mm, d.cubit_mm);
  EXPECT_EQ(r.allow_last_push, d.allow_last_push);
  EXPECT_EQ(robot_to_json(robot_from_json(json::object())), robot_to_json(d));
  RobotSettings custom;
  custom.pad_cubits = 0.25;
  custom.allow_tilt = false;
  custom.wrist_roll_min_deg = -180;
  EXPECT_EQ(robot_to_json(robot_from_json(robot_to_json(custom))), robot_to_json(custom));
}

TEST(RobotJson, ErrorsNameTheKeyUnderTheGivenPrefix) {
  try {
    robot_from_json(json::parse(R"({"cubit": 25})"), "job.robot");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "job.robot.cubit");
    EXPECT_NE(std::string(e.what()).find("'cubit'"), std::string::npos);
  }
  EXPECT_THROW(
      robot_from_json(json::parse(R"({"wrist_roll_min_deg": 10, "wrist_roll_max_deg": 0})")),
      InputError);
}

TEST(LayoutJson, RoundTripAndErrors) {
  const Layout layout = {{"vee", "b2", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
                         {"zed", "b6", {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}}}};
  const json j = layout_to_json(layout);
  EXPECT_EQ(j[1]["location"], "b6");
  EXPECT_EQ(layout_to_json(layout_from_json(j)), j);
  json bad = j;
  bad[1].erase("cells");
  try {
    layout_from_json(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "layout[1].cells");
  }
}

}  // namespace
}  // namespace somaplan
