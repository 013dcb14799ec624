// The plan checker: the project's referee. It replays a plan step by step against RULES.md
// (sections 1-7 and 9) and reports the first rule the plan breaks. It is written from the rules
// text alone and shares no search code with the planner: it never searches for a plan, only
// tests the poses and grasps the plan states (the few small choices a plan leaves open, such as
// which quarter turn about the vertical maps one pose onto the next, it tries exhaustively).
//
// Conventions (docs/plan-format.md states them in full; the planner must follow them):
// - R(a, q) is q quarter turns about the positive axis a, right-hand rule:
//   R(x,1): (x,y,z) -> (x,-z,y); R(y,1): (x,y,z) -> (z,y,-x); R(z,1): (x,y,z) -> (-y,x,z).
// - A tilt of t degrees (put_tilt, get_tilt) is R(b, t/90) about the positive direction of the
//   finger axis b of the grasp it belongs to, in the regrasp table's frame, through the gripped
//   cubie.
// - Put-down: table = R(b, put_tilt/90) * Rz^k * (held - g) + put_grasp.cubie for some k in 0..3
//   with Rz^k mapping the held finger axis onto +-b.
// - Get: the gripper points along d = R(b', get_tilt/90) * (0,0,-1); the gripped cubie is one of
//   the cubies nearest the gripper, minimising dot(cell, d) over the table pose (get_tilt = 0:
//   the top layer). After a tilted get the gripper untilts: held = R(b', -get_tilt/90) *
//   (table - get_grasp.cubie).
// - Put: final = Rz^k * (held - g) + put_grasp.cubie for some k with Rz^k mapping the held finger
//   axis onto +-put_grasp.axis.
// - Steps are numbered from 0; step -1 means the plan as a whole.
//
// Cost: a few microseconds per part; no allocation beyond a handful of small scratch buffers per
// call, so that the census can check every plan it finds.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "somaplan/geometry/geometry.h"
#include "somaplan/plan/plan.h"

namespace somaplan {

struct Violation {
  std::string rule;  // RULES.md section and short name, e.g. "4.3 fingers" (list: plan-format.md)
  int step = -1;     // index into Plan.steps; -1 for the plan as a whole
  std::string part;  // the part concerned, "" when none
  std::string message;  // what is wrong, naming the cells and the other parts involved
  Cells cells;          // the cells involved (finger cell, unsupported cubie, ...)
};

// The first broken rule, in replay order (see plan-format.md), or nullopt when the plan obeys
// every rule. Never throws on a malformed plan: every defect is a Violation.
std::optional<Violation> check_plan(const Plan& plan);

// "rule 4.3 (fingers): step 5 (tee): finger cell (1,2,1) of grasp at (1,1,1) axis y is
// occupied by ell"
std::string to_string(const Violation& v);

// {"rule", "step", "part", "message", "cells"}; the verdict form adds "ok".
nlohmann::json violation_to_json(const Violation& v);
// {"ok": true} or {"ok": false, "violation": {...}, "text": to_string(v)}.
nlohmann::json verdict_to_json(const std::optional<Violation>& v);

}  // namespace somaplan
