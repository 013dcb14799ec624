// check_plan accepts the hand-built plans of plans.h and refuses each one-rule mutation of them
// with the rule id and step that names what was broken.
#include "somaplan/check/check.h"

#include <gtest/gtest.h>

#include "plans.h"

namespace somaplan {
namespace {

using namespace testplans;

// Asserts the first broken rule and its step, and returns the violation for further checks.
Violation expect_broken(const Plan& plan, const std::string& rule, int step) {
  const std::optional<Violation> v = check_plan(plan);
  EXPECT_TRUE(v.has_value()) << "expected rule " << rule << " to be broken";
  if (!v) return {};
  EXPECT_EQ(v->rule, rule) << to_string(*v);
  EXPECT_EQ(v->step, step) << to_string(*v);
  return *v;
}

void expect_ok(const Plan& plan) {
  const std::optional<Violation> v = check_plan(plan);
  EXPECT_FALSE(v.has_value()) << to_string(*v);
}

TEST(CheckPlan, AcceptsTheHandBuiltPlans) {
  expect_ok(plan_push());
  expect_ok(plan_tilted_get());
  expect_ok(plan_tilted_puts());
  expect_ok(plan_standing_last());
}

TEST(CheckPlan, AcceptsTheTiltedGetAlsoWhenRobotDisallowsPushes) {
  Plan p = plan_tilted_get();
  p.robot.allow_last_push = false;
  expect_ok(p);
}

// ---- Rule 1 ----

TEST(CheckPlan, Rule1FinalCellOutsideTheTarget) {
  Plan p = plan_push();
  p.steps[0].final_cells = {{0, 0, 1}, {1, 0, 1}};  // lifted one layer, grasp with it
  p.steps[0].put_grasp.cubie = {0, 0, 1};
  const Violation v = expect_broken(p, "1 cover", 0);
  EXPECT_EQ(v.part, "d1");
  EXPECT_EQ(v.cells, (Cells{{0, 0, 1}}));
}

TEST(CheckPlan, Rule1OverlapWithAnEarlierPart) {
  Plan p = plan_push();
  p.steps[1].final_cells = {{0, 0, 0}, {1, 0, 0}};
  p.steps[1].put_grasp.cubie = {0, 0, 0};
  p.steps[1].push.reset();
  const Violation v = expect_broken(p, "1 cover", 1);
  EXPECT_NE(v.message.find("already filled by d1"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule1FinalCellsNotCongruentToThePart) {
  Plan p = plan_tilted_get();
  p.steps[0].final_cells = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // a straight tromino, not a vee
  expect_broken(p, "1 congruent", 0);
}

TEST(CheckPlan, Rule1MissingPart) {
  Plan p = plan_tilted_get();
  p.steps.pop_back();
  const Violation v = expect_broken(p, "1 parts", -1);
  EXPECT_EQ(v.part, "domino");
}

TEST(CheckPlan, Rule1PartTwice) {
  Plan p = plan_push();
  p.steps[1].part = "d1";
  expect_broken(p, "1 parts", 1);
}

TEST(CheckPlan, Rule1UnknownPart) {
  Plan p = plan_push();
  p.steps[1].part = "tee";
  expect_broken(p, "1 parts", 1);
}

TEST(CheckPlan, Rule1PartSetVolumeMustMatchTheTarget) {
  Plan p = plan_push();
  p.parts[1].cells.push_back({2, 0, 0});
  expect_broken(p, "1 parts", -1);
}

TEST(CheckPlan, Rule1TargetOffTheTable) {
  Plan p = plan_push();
  for (Cell& c : p.target.cells) c.z += 1;
  expect_broken(p, "1 target", -1);
}

// ---- Rule 2 ----

TEST(CheckPlan, Rule2WrongCentre) {
  Plan p = plan_tilted_get();
  p.centre = {0, 0, 0};
  const Violation v = expect_broken(p, "2 centre", -1);
  EXPECT_EQ(v.cells, (Cells{{0, 0, 0}, {1, 0, 0}}));
}

TEST(CheckPlan, Rule2CentreFloorsNegativeHalves) {
  // x spans -1..0: floor(-1/2) = -1, not 0.
  Plan p = plan_push();
  for (Cell& c : p.target.cells) c.x -= 1;
  for (Step& s : p.steps) {
    for (Cell& c : s.final_cells) c.x -= 1;
    s.put_grasp.cubie.x -= 1;
    if (s.push)
      for (Cell& c : s.push->displaced) c.x -= 1;
  }
  p.centre = {-1, 0, 0};
  expect_ok(p);
  p.centre = {0, 0, 0};
  expect_broken(p, "2 centre", -1);
}

TEST(CheckPlan, Rule2SharedLocation) {
  Plan p = plan_push();
  p.steps[1].location = "b1";
  expect_broken(p, "2 location", 1);
}

TEST(CheckPlan, Rule2PresentedNotResting) {
  Plan p = plan_push();
  p.steps[0].presented = {{0, 0, 1}, {1, 0, 1}};
  p.steps[0].acquire_grasp.cubie = {0, 0, 1};
  expect_broken(p, "2 presented", 0);
}

TEST(CheckPlan, Rule2PresentedNotThePart) {
  Plan p = plan_push();
  p.steps[0].presented = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  expect_broken(p, "2 presented", 0);
}

TEST(CheckPlan, Rule6UnstablePresentation) {
  // The ell standing on one end of its arm: centre x = 1.25, outside the foot square [0, 1].
  Plan p = plan_tilted_puts();
  p.steps[1].presented = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}};
  p.steps[1].acquire_grasp.cubie = {2, 0, 1};
  const Violation v = expect_broken(p, "6 stable", 1);
  EXPECT_EQ(v.part, "ell");
}

// ---- Rule 3 ----

TEST(CheckPlan, Rule3AcquisitionCubieNotInThePart) {
  Plan p = plan_push();
  p.steps[0].acquire_grasp.cubie = {5, 5, 0};
  expect_broken(p, "3 cubie", 0);
}

TEST(CheckPlan, Rule3AcquisitionNotInTopLayer) {
  Plan p = plan_tilted_puts();
  p.steps[1].acquire_grasp.cubie = {1, 0, 0};
  expect_broken(p, "3.2 top layer", 1);
}

TEST(CheckPlan, Rule3AcquisitionFingerBlockedByThePart) {
  Plan p = plan_push();
  p.steps[0].acquire_grasp.axis = X;  // the other cubie sits at (1,0,0)
  const Violation v = expect_broken(p, "3.1 fingers", 0);
  EXPECT_EQ(v.cells, (Cells{{1, 0, 0}, {0, 0, 0}}));
}

TEST(CheckPlan, Rule3GetNeedsBothAxesFree) {
  Plan p = plan_push();
  p.steps[0].acquisition = Acquisition::get;  // axis y is free, axis x is not
  expect_broken(p, "3 get", 0);
}

TEST(CheckPlan, Rule3PickIsAllowedWhereAGetWouldDo) {
  Plan p = plan_tilted_get();
  p.steps[0].acquisition = Acquisition::pick;
  expect_ok(p);
}

// ---- Rule 4 ----

TEST(CheckPlan, Rule4SupportUnsupportedCubie) {
  // The ell first: its arm (1,0,2) would hang over the empty (1,0,1).
  Plan p = plan_tilted_puts();
  std::swap(p.steps[0], p.steps[1]);
  const Violation v = expect_broken(p, "4.2 support", 0);
  EXPECT_EQ(v.cells, (Cells{{1, 0, 2}}));
}

TEST(CheckPlan, Rule4FingerOnAnEarlierPart) {
  Plan p = plan_tilted_get();
  // A quarter turn the other way grips (2,0,0) with axis x: a finger lands on the vee's (1,0,0).
  p.steps[1].put_grasp = grasp({2, 0, 0}, X);
  const Violation v = expect_broken(p, "4.3 fingers", 1);
  EXPECT_EQ(to_string(v),
            "rule 4.3 (fingers): step 1 (domino): finger cell (1,0,0) of put grasp at (2,0,0) "
            "axis x is occupied by vee");
}

TEST(CheckPlan, Rule4WithoutThePushTheLastDominoHasNoGrasp) {
  Plan p = plan_push();
  p.steps[1].push.reset();
  const Violation v = expect_broken(p, "4.3 fingers", 1);
  EXPECT_NE(v.message.find("occupied by d1"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule4GripperClearance) {
  Plan p = plan_standing_last();
  std::swap(p.steps[0], p.steps[1]);  // pads travel with their steps and stay right
  const Violation v = expect_broken(p, "4.4 clearance", 1);
  EXPECT_EQ(v.cells, (Cells{{2, 0, 0}}));
}

TEST(CheckPlan, Rule4PushOnlyForTheLastPart) {
  Plan p = plan_push();
  p.steps[0].push = Push{Y, -1, {{0, -1, 0}, {1, -1, 0}}};  // geometrically fine
  expect_broken(p, "4 push", 0);
}

TEST(CheckPlan, Rule4PushAlongTheWrongAxis) {
  Plan p = plan_push();
  p.steps[1].push = Push{X, 1, {{1, 1, 0}, {2, 1, 0}}};
  const Violation v = expect_broken(p, "4 push", 1);
  EXPECT_NE(v.message.find("not along the finger axis y"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule4PushDisplacedCellsMustBeTheFinalShifted) {
  Plan p = plan_push();
  p.steps[1].push->displaced = {{0, 3, 0}, {1, 3, 0}};
  expect_broken(p, "4 push", 1);
}

TEST(CheckPlan, Rule4PushDisplacedPoseBlocked) {
  Plan p = plan_push();
  p.steps[1].push = Push{Y, -1, {{0, 0, 0}, {1, 0, 0}}};  // onto d1
  const Violation v = expect_broken(p, "4 push free", 1);
  EXPECT_NE(v.message.find("occupied by d1"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule4PushNeedsTheRobotToAllowIt) {
  Plan p = plan_push();
  p.robot.allow_last_push = false;
  expect_broken(p, "4 push", 1);
}

// ---- Rule 5 ----

TEST(CheckPlan, Rule5TooManyManipulations) {
  Plan p = plan_tilted_puts();
  p.robot.max_manipulations = 0;
  expect_broken(p, "5 count", 0);
}

TEST(CheckPlan, Rule5TiltOutsideTheThreeValues) {
  Plan p = plan_tilted_puts();
  p.steps[0].manipulations[0].put_tilt = 45;
  expect_broken(p, "5 tilt", 0);
}

TEST(CheckPlan, Rule5TiltWhenTheWristCannotTilt) {
  Plan p = plan_tilted_get();
  p.robot.allow_tilt = false;
  const Violation v = expect_broken(p, "5 tilt", 0);
  EXPECT_NE(v.message.find("get tilt +90"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule5TablePoseNotReachedByThatTilt) {
  // -90 about +y lays the ell's column along +x (or, after a half turn, mirrored): neither is
  // the table pose of plan C, whose arm points +x from the column top.
  Plan p = plan_tilted_puts();
  p.steps[1].manipulations[0].put_tilt = -90;
  expect_broken(p, "5.1 table", 1);
}

TEST(CheckPlan, Rule5OppositeTiltIsTheSameAfterAHalfTurnForASymmetricPose) {
  // R(y,-1) Rz^2 = Rz^2 R(y,1): a standing domino looks the same either way, so -90 reaches
  // the table pose of plan C's domino too.
  Plan p = plan_tilted_puts();
  p.steps[0].manipulations[0].put_tilt = -90;
  expect_ok(p);
}

TEST(CheckPlan, Rule5TablePoseNotResting) {
  Plan p = plan_tilted_get();
  for (Cell& c : p.steps[0].manipulations[0].table) c.z += 1;
  p.steps[0].manipulations[0].put_grasp.cubie.z += 1;
  expect_broken(p, "5.1 table", 0);
}

TEST(CheckPlan, Rule5TablePoseUnstable) {
  // The ell presented standing tall on its foot, got at the column top, tilted +90 about +y:
  // R(y,1) turns (0,0,-2) (0,0,-1) (0,0,0) (1,0,-2) into (-2,0,0) (-1,0,0) (0,0,0) (-2,0,-1);
  // resting, it stands on (-2,0,0) alone with its centre at x = -0.75, outside [-2, -1].
  Plan p = plan_tilted_puts();
  Step& e = p.steps[1];
  e.presented = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 0}};
  e.acquire_grasp = grasp({0, 0, 2}, Y);
  e.manipulations[0].table = {{-2, 0, 1}, {-1, 0, 1}, {0, 0, 1}, {-2, 0, 0}};
  e.manipulations[0].put_grasp = grasp({0, 0, 1}, Y);
  const Violation v = expect_broken(p, "6 stable", 1);
  EXPECT_NE(v.message.find("manipulation 0"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule5GrippedCubieInTheTableBottomLayer) {
  // -90 about +y: R(y,-1)(x,y,z) = (-z,y,x) lays the column along +x with the gripped cubie at
  // the bottom: (0,0,0) (1,0,0) (1,0,1) (1,0,2), stable but gripped at (0,0,0).
  Plan p = plan_tilted_puts();
  Manipulation& m = p.steps[1].manipulations[0];
  m.put_tilt = -90;
  m.table = {{1, 0, 0}, {1, 0, 1}, {1, 0, 2}, {0, 0, 0}};
  m.put_grasp = grasp({0, 0, 0}, Y);
  expect_broken(p, "5.1 bottom", 1);
}

TEST(CheckPlan, Rule5GetCubieNotNearestTheGripper) {
  // Tilted +90 about +y the gripper points R(y,1)(0,0,-1) = (-1,0,0): nearest is x = 1.
  Plan p = plan_tilted_get();
  p.steps[0].manipulations[0].get_grasp.axis = Y;
  const Violation v = expect_broken(p, "5.2 nearest", 0);
  EXPECT_NE(v.message.find("(-1,0,0)"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule5GetCubieInTheBottomLayer) {
  Plan p = plan_tilted_get();
  p.steps[0].manipulations[0].get_grasp.cubie = {0, 0, 0};  // nearest (y = 0) but at the bottom
  expect_broken(p, "5.2 bottom", 0);
}

TEST(CheckPlan, Rule5GetCubieNotInTheTablePose) {
  Plan p = plan_tilted_get();
  p.steps[0].manipulations[0].get_grasp.cubie = {3, 3, 3};
  expect_broken(p, "5.2 cubie", 0);
}

TEST(CheckPlan, Rule5GetFingerOnThePart) {
  Plan p = plan_tilted_puts();
  p.steps[1].manipulations[0].get_grasp.axis = X;  // the arm (1,0,2) is beside the column top
  const Violation v = expect_broken(p, "5.2 fingers", 1);
  EXPECT_EQ(v.cells, (Cells{{1, 0, 2}, {0, 0, 2}}));
}

TEST(CheckPlan, Rule5FinalPoseNeedsMoreThanAVerticalTurn) {
  // Without the regrasp the vee is still standing: no turn about the vertical lays it flat.
  Plan p = plan_tilted_get();
  p.steps[0].manipulations.clear();
  expect_broken(p, "5 chain", 0);
}

TEST(CheckPlan, Rule5PutGraspMustBeTheHeldGraspsImage) {
  Plan p = plan_tilted_get();
  p.steps[0].put_grasp.axis = Y;  // the cells map, the finger axis does not
  expect_broken(p, "5 chain", 0);
  p = plan_tilted_get();
  p.steps[0].put_grasp.cubie = {1, 0, 0};  // a cubie of the part, but not the gripped one
  expect_broken(p, "5 chain", 0);
}

TEST(CheckPlan, Rule5AnyQuarterTurnAboutTheVerticalIsFree) {
  // d1 gripped at its other end: a half turn Rz^2 maps the held (0,0,0) (1,0,0) onto the final
  // cells with the gripped cubie at (1,0,0); axis y maps onto -y, the same unsigned axis.
  Plan p = plan_push();
  p.steps[0].put_grasp.cubie = {1, 0, 0};
  expect_ok(p);
}

TEST(CheckPlan, Rule5GetTiltSignDecidesTheHandOfTheFlatVee) {
  // Tilted -90 the gripper points (0,-1,0); untilting by R(x,+1) gives held (0,1,0) (1,1,0)
  // (0,0,0): the mirror of the +90 result, which no vertical turn undoes. A quarter turn Rz
  // brings the gripped arm end to (1,0,0) with axis y; the +90 plan's grasp no longer fits.
  Plan p = plan_tilted_get();
  p.steps[0].manipulations[0].get_tilt = -90;
  expect_broken(p, "5 chain", 0);
  p.steps[0].put_grasp = grasp({1, 0, 0}, Y);
  expect_ok(p);
}

// ---- Rule 7 ----

TEST(CheckPlan, Rule7WrongPadOffset) {
  Plan p = plan_tilted_get();
  p.steps[1].pad_x = 0;
  const Violation v = expect_broken(p, "7 pads", 1);
  EXPECT_NE(v.message.find("the rule gives (1,0)"), std::string::npos) << v.message;
}

TEST(CheckPlan, Rule7PadsAlongY) {
  Plan p = plan_push();
  p.steps[1].pad_y = 2;
  expect_broken(p, "7 pads", 1);
}

// ---- Output forms ----

TEST(CheckPlan, VerdictJson) {
  EXPECT_EQ(verdict_to_json(check_plan(plan_push())), nlohmann::json({{"ok", true}}));
  Plan p = plan_push();
  p.steps[1].location = "b1";
  const nlohmann::json j = verdict_to_json(check_plan(p));
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["violation"]["rule"], "2 location");
  EXPECT_EQ(j["violation"]["step"], 1);
  EXPECT_EQ(j["violation"]["part"], "d2");
  EXPECT_EQ(j["text"], "rule 2 (location): step 1 (d2): location b1 is also d1's (step 0)");
}

}  // namespace
}  // namespace somaplan
