// The wrist's roll: the last stage of planning (the source's "unforeseen complication").
//
// A plan's grasps have unsigned finger axes: a downward grip and the same grip turned 180 degrees
// are alike for planning. The robot must pick one of them for every grip, and the roll joint
// (joint 4 of the Adept) has a limited range. resolve_wrist makes that choice for every grip of
// every step, so that the VAL II emitter only translates.
//
// The model (docs/val2.md, "The wrist"):
// - A roll is in degrees, a multiple of 90, not reduced modulo 360. It is the wrist's turn about
//   the vertical (right-hand rule about +z) from its reading at the taught location the grip is
//   relative to; every location is taught with the roll joint at 0 and the fingers closing along
//   that location's x axis. So at roll r the fingers close along Rz(r)*x: roll 0 or +-180 for
//   finger axis x, +-90 or +-270 for y.
// - While the gripper holds the part (a carry), the part turns with the wrist: from a grip at
//   roll r0 to the next at r1 the part turns r1 - r0 about the vertical. An unladen wrist turns
//   freely (between a release and the next grip).
// - A tilt t of the plan (about the positive finger axis, plan-format.md) is the gripper's turn
//   about its own finger axis: roll_sign(r) * t in the gripper's frame (the VAL II RY angle).
// - Every grip's roll must lie in [robot.wrist_roll_min_deg, robot.wrist_roll_max_deg].
//
// Cost: a handful of small vectors per step; no search beyond at most a few candidate rolls per
// grip (a shortest-path over the step's grip sequence).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "somaplan/geometry/geometry.h"
#include "somaplan/plan/plan.h"
#include "somaplan/geometry/robot.h"

namespace somaplan {

// The roll of one regrasp: the put-down grip and the get grip on the regrasp table.
struct ManipulationRolls {
  int put_roll = 0;
  int get_roll = 0;
};

// The rolls of every grip of one step, in the order the robot makes them.
struct StepRolls {
  int pat_y_roll = 90;   // zpatget's pat along the presentation frame's y (fingers along y)
  int pat_x_roll = 0;    // ... and along its x
  int first_roll = 0;    // get only: the first grasp, perpendicular to the acquisition grasp
  int acquire_roll = 0;  // the acquisition grasp (get: the second grasp)
  std::vector<ManipulationRolls> manipulations;
  int put_roll = 0;  // the put into the assemblage (for a pushed part: at the displaced pose)
};

struct WristPlan {
  std::vector<StepRolls> steps;  // one per Plan.steps entry
};

// Why no roll fits: the step and the motion, in words.
struct WristError {
  int step = -1;  // index into Plan.steps
  std::string part;
  std::string motion;  // e.g. "carry from the regrasp table (manipulation 1) to the assembly"
  std::string message;
};

std::string to_string(const WristError& e);  // "step 3 (zed): carry ...: message"

struct WristResult {
  WristPlan plan;  // meaningful only when ok()
  std::optional<WristError> error;
  bool ok() const { return !error; }
};

// Chooses every grip's roll within the robot's roll range, minimising the wrist's total turn
// over each step's grips (starting and ending at roll 0, the park reading). The plan's poses
// must chain (check_plan passes); where they do not, the error says which carry does not.
WristResult resolve_wrist(const Plan& plan, const RobotSettings& robot);

// Independent verification of a wrist plan: every roll within range, each grip's fingers along
// the plan's finger axis, each carry's turn mapping the held pose onto the next one. nullopt when
// the wrist plan is sound.
std::optional<WristError> check_wrist(const Plan& plan, const WristPlan& wrist,
                                      const RobotSettings& robot);

// --- Roll arithmetic shared by the emitter and the parser -----------------------------------

// Rz(roll) as a grid rotation; roll must be a multiple of 90.
Rotation roll_rotation(int roll);
// The finger axis at this roll (x for 0 mod 180, y for 90 mod 180).
FingerAxis roll_axis(int roll);
// +1 when the fingers' positive direction Rz(roll)*x is +x or +y, -1 when it is -x or -y.
int roll_sign(int roll);
// The unit cell vector along the gripper's finger direction, Rz(roll)*(1,0,0).
Cell roll_finger_vector(int roll);

// The pose of a part relative to its gripped cubie, untilted, and the finger axis: what a carry
// moves. The turns (multiples of 90 in 0..270) about the vertical that map `from` onto `to`
// cell for cell with the finger axis onto itself.
struct HeldPose {
  Cells cells;  // relative to the gripped cubie, sorted
  FingerAxis axis = FingerAxis::x;
};
std::vector<int> carry_turns(const HeldPose& from, const HeldPose& to);

}  // namespace somaplan
