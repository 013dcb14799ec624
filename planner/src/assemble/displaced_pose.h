// Whether the last part's push (RULES.md 4) is physically honest: released at its displaced
// pose, the part rests there, stable, and stays stable while it is pushed into its final cells.
//
// RULES.md 4 says support is *not* required at the displaced pose (with full support the cube has
// no assemblable solution). But the robot opens its fingers there: a part with nothing under it
// falls (a whole cubit or more, beyond any drop allowance, and then it is a layer too low to be
// pushed in), and a part resting on too little topples. This is a reading stricter than RULES.md
// 4, applied by the planner only (plans stay legal for the checker, which follows RULES.md alone):
// - a cubie rests where its bottom face is on the table (the assemblage's lowest level) or on a
//   cubie of the assemblage (every other part: the push is only ever the last part's);
// - the part is stable when the centre of its cubie centres, seen from above, is strictly inside
//   the convex hull of the squares it rests on (RULES.md 6 applied to the supported squares);
// - it must be stable at the displaced pose and at every sixteenth of the push on its way in
//   (during the push each cubie rests on the part of its start and end columns still under it).
// At the final cells RULES.md 4.2 supports every column, so the end of the push is stable.
#pragma once

#include <functional>

#include "ordering.h"
#include "somaplan/geometry/geometry.h"

namespace somaplan::detail {

// final_cells: the part's final cells; shift: displaced minus final, one cell along x or y.
// rests_on(c): whether something other than the part holds the part up under cell c (the table
// at the lowest level, or an assemblage cubie in the cell below c).
bool push_settles(const Cells& final_cells, Cell shift, const std::function<bool(Cell)>& rests_on);

// Drops the push options whose displaced pose does not settle (PutOption::settles). Returns how
// many were dropped. The searches then never choose them (PlanOptions::settled_push).
int drop_unsettled_pushes(SolutionModel* m);

}  // namespace somaplan::detail
