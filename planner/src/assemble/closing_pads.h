// Stability while the pads close: the final pats (zvpaticube) drive the parts from their padded
// poses (RULES.md 7) to their cells row by row, so for a while some parts are closed and others
// still stand at their pads. A part resting on a support that has been closed while it has not
// (or the other way round) can be left on a thin strip and topple (issue 11: Bedlam's F and X).
// A reading stricter than RULES.md 6-7, for the planner only (plans stay legal for the checker):
// - first along x (the y offsets at the pads), then along y (every x offset closed), each part
//   and each part its bottom squares could rest on (a cubie one layer down, within one cell
//   across) is either at its pad offset or closed (offset 0), in every combination, since the
//   order in which a pat closes them is not the planner's to know;
// - in each, the part rests stably on the table and on those parts' tops (displaced_pose.h's
//   rests_stably; a bottom square with nothing under it holds nothing).
#pragma once

#include "pads.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {

// The most parts (the part itself and those it could rest on) with a pad along one axis whose
// combinations are enumerated: 2^12 per part and axis.
inline constexpr size_t kMaxPaddedNear = 12;

// Whether every part of s stays stable in every such combination. -1 in *unstable when so, else
// the first part that can topple. A part with more than kMaxPaddedNear parts to combine is not
// checked: false, that part in *unstable, and *too_many set (false otherwise).
bool pads_close_stably(const Shape& target, const Solution& s, const Pads& pads, double pad_cubits,
                       int* unstable = nullptr, bool* too_many = nullptr);

}  // namespace somaplan::detail
