// Whether the last part's push (RULES.md 4) is physically honest: released at its displaced
// pose, the part rests there, stable, and stays stable while it is pushed into its final cells.
//
// RULES.md 4 says support is *not* required at the displaced pose (with full support the cube has
// no assemblable solution). But the robot opens its fingers there: a part with nothing under it
// falls (a whole cubit or more, beyond any drop allowance, and then it is a layer too low to be
// pushed in), and a part resting on too little topples. This is a reading stricter than RULES.md
// 4, applied by the planner only (plans stay legal for the checker, which follows RULES.md alone):
// - the part rests on the table (the target's lowest level) and on the tops of the other parts'
//   cubies (the push is only ever the last part's, so every other part is in), each part where
//   it really stands: displaced by its own pads (RULES.md 7), and so is the pushed part;
// - it is stable when the centre of its cubie centres, seen from above, is strictly inside the
//   convex hull of the squares it rests on, each clipped to what it rests on (RULES.md 6 applied
//   to the supported squares);
// - it must be stable at the displaced pose and at every sixteenth of the push on its way in.
// At the final cells RULES.md 4.2 supports every column, so the end of the push is stable.
#pragma once

#include <vector>

#include "ordering.h"
#include "pads.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {

// A horizontal square or rectangle, seen from above, in cubits of the target frame.
struct Square {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// What the pushed part can rest on: tops[k] are the support tops at height table_z + k (the
// bottom face of a cubie in layer table_z + k), each where it really stands.
struct Supports {
  int table_z = 0;
  std::vector<std::vector<Square>> tops;
};

// Whether a part whose cubie centres average (cx, cy) rests stably on the contact squares (each
// of its bottom squares clipped to what it rests on): strictly inside their convex hull.
bool rests_stably(const std::vector<Square>& contacts, double cx, double cy);

// final_cells: the pushed part's final cells; shift: displaced minus final, one cell along x or
// y; pad: the pushed part's own pad displacement (x, y), cubits.
bool push_settles(const Cells& final_cells, Cell shift, double pad_x, double pad_y,
                  const Supports& supports);

// The supports every part of the solution but `pushed` gives, the table included.
Supports supports_without(const Shape& target, const Solution& s, const Pads& pads,
                          double pad_cubits, int pushed);

// Drops the push options (RULES.md 4) whose part does not settle; the searches then never choose
// them (PlanOptions::settled_push). Only options with a valid grasp once all the other parts are
// in are judged (the others can never be used). Returns how many were dropped.
int drop_unsettled_pushes(const Shape& target, const Solution& s, const Pads& pads,
                          double pad_cubits, SolutionModel* m);

}  // namespace somaplan::detail
