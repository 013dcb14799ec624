// Hand-built plans that obey RULES.md, worked out on paper from the conventions of
// docs/plan-format.md (the derivations are in the comments), for the checker's tests to accept
// and then break one rule at a time.
#pragma once

#include <string>

#include "somaplan/plan/plan.h"

namespace somaplan::testplans {

inline Part domino(std::string name) {
  return {std::move(name), {{0, 0, 0}, {1, 0, 0}}};
}
inline Part vee() {
  return {"vee", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
}
inline Part ell() {
  return {"ell", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}};
}

inline Grasp grasp(Cell c, FingerAxis a) {
  return {c, a};
}
constexpr FingerAxis X = FingerAxis::x;
constexpr FingerAxis Y = FingerAxis::y;

// A domino lying flat, picked at one end across its length (a get is impossible: along x the
// other cubie blocks a finger).
inline Step flat_domino_step(std::string part, std::string location) {
  Step s;
  s.part = std::move(part);
  s.location = std::move(location);
  s.presented = {{0, 0, 0}, {1, 0, 0}};
  s.acquisition = Acquisition::pick;
  s.acquire_grasp = grasp({0, 0, 0}, Y);
  return s;
}

// Plan A: two dominoes fill a 2x2 square; the second is pushed in (the first blocks its finger).
//   d1 -> (0,0,0) (1,0,0), put grasp (0,0,0) axis y: fingers (0,+-1,0) free.
//   d2 -> (0,1,0) (1,1,0): every downward put grasp has a finger on d1 or on d2 itself, so it
//   is put down at y + 1 (displaced (0,2,0) (1,2,0), grasp (0,2,0) axis y: fingers (0,1,0),
//   (0,3,0) free) and pushed back along -y. Pads: d2 touches d1 across its -y faces -> (0,1).
inline Plan plan_push() {
  Plan p;
  p.target = {"square", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}};
  p.parts = {domino("d1"), domino("d2")};
  p.centre = {0, 0, 0};
  Step a = flat_domino_step("d1", "b1");
  a.final_cells = {{0, 0, 0}, {1, 0, 0}};
  a.put_grasp = grasp({0, 0, 0}, Y);
  Step b = flat_domino_step("d2", "b2");
  b.final_cells = {{0, 1, 0}, {1, 1, 0}};
  b.put_grasp = grasp({0, 1, 0}, Y);
  b.push = Push{Y, 1, {{0, 2, 0}, {1, 2, 0}}};
  b.pad_y = 1;
  p.steps = {a, b};
  return p;
}

// Plan B: a vee and a domino fill a U; the vee is presented standing and must lie flat, so it is
// regrasped with a tilted get.
//   vee presented (0,0,0) (1,0,0) (0,0,1), got at the up cubie (0,0,1), axis x. Put down
//   untilted as presented (put grasp (0,0,1) x). Get tilted +90 about +x: the gripper points
//   R(x,1)(0,0,-1) = (0,1,0); every cubie has y = 0, so (0,0,1) is nearest and not in the bottom
//   layer. Untilting by R(x,-1) about it: held = (0,-1,0) (1,-1,0) (0,0,0), axis x, flat.
//   Put at (0,1,0) axis x, no vertical turn: final (0,0,0) (1,0,0) (0,1,0).
//   domino picked at (0,0,0) axis y, held (0,0,0) (1,0,0); a quarter turn Rz^3 maps it to
//   (2,1,0) (2,0,0) with axis x: put grasp (2,1,0) x, fingers (1,1,0) and (3,1,0) free.
//   Pads: the domino's (2,0,0) touches the vee's (1,0,0) across -x -> (1,0).
inline Plan plan_tilted_get() {
  Plan p;
  p.target = {"u", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 0}}};
  p.parts = {vee(), domino("domino")};
  p.centre = {1, 0, 0};
  Step v;
  v.part = "vee";
  v.location = "b2";
  v.presented = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  v.acquisition = Acquisition::get;
  v.acquire_grasp = grasp({0, 0, 1}, X);
  Manipulation m;
  m.put_tilt = 0;
  m.table = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  m.put_grasp = grasp({0, 0, 1}, X);
  m.get_tilt = 90;
  m.get_grasp = grasp({0, 0, 1}, X);
  v.manipulations = {m};
  v.final_cells = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  v.put_grasp = grasp({0, 1, 0}, X);
  Step d = flat_domino_step("domino", "b1");
  d.final_cells = {{2, 0, 0}, {2, 1, 0}};
  d.put_grasp = grasp({2, 1, 0}, X);
  d.pad_x = 1;
  p.steps = {v, d};
  return p;
}

// Plan C: a domino and an ell fill a 2x1x3 slab; both are stood up by tilted put-downs.
//   domino picked flat at (0,0,0) axis y; put tilted +90 about +y: R(y,1)(1,0,0) = (0,0,-1), so
//   on the table it stands (0,0,0) (0,0,1) gripped at (0,0,1); got downward at (0,0,1) axis x;
//   put at (1,0,1) axis x: final (1,0,0) (1,0,1).
//   ell presented (0,0,0) (1,0,0) (2,0,0) (0,0,1), got at (0,0,1) axis y; held (0,0,-1) (1,0,-1)
//   (2,0,-1) (0,0,0). Put tilted +90 about +y: R(y,1)(x,y,z) = (z,y,-x) gives (-1,0,0)
//   (-1,0,-1) (-1,0,-2) (0,0,0); with the gripped cubie at (1,0,2) the table pose is (0,0,0)
//   (0,0,1) (0,0,2) (1,0,2): a column with an arm at the top, stable (centre x 0.75 inside
//   [0,1]). Got downward at the column top (0,0,2) axis y; held (0,0,0) (0,0,-1) (0,0,-2)
//   (1,0,0). Put at (0,0,2) axis y: final column x = 0, arm (1,0,2) resting on the domino.
//   Pads: the domino's (1,0,0) touches the ell's (0,0,0) across -x -> (1,0).
inline Plan plan_tilted_puts() {
  Plan p;
  p.target = {"slab", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}, {0, 0, 2}, {1, 0, 2}}};
  p.parts = {ell(), domino("domino")};
  p.centre = {0, 0, 0};
  Step d = flat_domino_step("domino", "b1");
  Manipulation dm;
  dm.put_tilt = 90;
  dm.table = {{0, 0, 0}, {0, 0, 1}};
  dm.put_grasp = grasp({0, 0, 1}, Y);
  dm.get_tilt = 0;
  dm.get_grasp = grasp({0, 0, 1}, X);
  d.manipulations = {dm};
  d.final_cells = {{1, 0, 0}, {1, 0, 1}};
  d.put_grasp = grasp({1, 0, 1}, X);
  d.pad_x = 1;
  Step e;
  e.part = "ell";
  e.location = "b3";
  e.presented = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}};
  e.acquisition = Acquisition::get;
  e.acquire_grasp = grasp({0, 0, 1}, Y);
  Manipulation em;
  em.put_tilt = 90;
  em.table = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}};
  em.put_grasp = grasp({1, 0, 2}, Y);
  em.get_tilt = 0;
  em.get_grasp = grasp({0, 0, 2}, Y);
  e.manipulations = {em};
  e.final_cells = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}};
  e.put_grasp = grasp({0, 0, 2}, Y);
  p.steps = {d, e};
  return p;
}

// Plan D: two dominoes make an ell: d2 lies flat at (1,0,0) (2,0,0) first (grasp (2,0,0) axis y
// after a half turn), then d1 is stood up as in plan C at (0,0,0) (0,0,1), put grasp (0,0,1)
// axis x: fingers (-1,0,1) and (1,0,1) free, gripped cubie above d2. The reverse order breaks
// gripper clearance: d2's gripped cubie (z = 0) would be below d1's top (z = 1).
inline Plan plan_standing_last() {
  Plan p;
  p.target = {"ell", {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {2, 0, 0}}};
  p.parts = {domino("d1"), domino("d2")};
  p.centre = {1, 0, 0};
  Step flat = flat_domino_step("d2", "b2");
  flat.final_cells = {{1, 0, 0}, {2, 0, 0}};
  flat.put_grasp = grasp({2, 0, 0}, Y);
  flat.pad_x = 1;
  Step standing = flat_domino_step("d1", "b1");
  Manipulation m;
  m.put_tilt = 90;
  m.table = {{0, 0, 0}, {0, 0, 1}};
  m.put_grasp = grasp({0, 0, 1}, Y);
  m.get_tilt = 0;
  m.get_grasp = grasp({0, 0, 1}, X);
  standing.manipulations = {m};
  standing.final_cells = {{0, 0, 0}, {0, 0, 1}};
  standing.put_grasp = grasp({0, 0, 1}, X);
  p.steps = {flat, standing};
  return p;
}

}  // namespace somaplan::testplans
