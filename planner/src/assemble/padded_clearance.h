// Clearance at the padded poses: the puts of RULES.md 4 replayed where the parts really stand,
// each displaced by its pads (RULES.md 7), not on whole cells.
//
// RULES.md 7 pads the faces that mate along an axis. Two parts that meet only at an edge (diagonal
// in a layer, or one a layer above the other's diagonal neighbour) get offsets along their own
// chains, and one can be moved by its pads into the other's row or column: their faces then touch
// with no pad between them, and any error of the put is a collision (issue 11: long_wall,
// high_wall). Likewise a pushed part's displaced pose touches parts it does not touch when in
// place, and a neighbour moved by its pads can reach across into a finger cell. A reading
// stricter than RULES.md 3-4, for the planner only (plans stay legal for the checker):
// - the put's squares: every cubie of the part where it is put down (its final cells, or for the
//   push its displaced cells) and, across the finger axis, its two finger cells, each moved by
//   the part's pads;
// - such a square conflicts with a cubie of another part (moved by that part's pads) in its layer
//   when the two overlap along one horizontal axis and touch or overlap along the other: they
//   would meet face to face with no pad. Meeting at an edge only, or a pad apart along either
//   axis, is clear. A cubie of a higher layer (the put comes straight down past it) conflicts
//   when the squares overlap;
// - for a finger cell only an overlap across the finger axis counts: along it, the finger's
//   thickness and spring-out leave room for a neighbour's pads (RULES.md 3 asks a cubit for both).
// A conflicting part joins the option's finger blockers (PutOption::fingers), so the searches
// treat it exactly as RULES.md 4.3: the put is invalid once that part is in.
#pragma once

#include "ordering.h"
#include "pads.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {

// Adds the parts each put option conflicts with at the padded poses to its fingers mask.
// Returns the number of (option, part) conflicts added beyond RULES.md 4.3's own.
int add_padded_conflicts(const Solution& s, const Pads& pads, double pad_cubits, SolutionModel* m);

}  // namespace somaplan::detail
