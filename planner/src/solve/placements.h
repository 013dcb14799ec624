// The parts expansion (the source's first stage): every placement of every part inside the
// target, precomputed once so that the search only selects from lists (optimisation 1).
//
// Private to the solver. Independent of the board width: cells are numbered 0..n-1 ("bits") in
// the search's cell order, and placements are lists of bits.
#pragma once

#include <cstdint>
#include <vector>

#include "somaplan/geometry/geometry.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {

// Parts of one shape (congruent to each other) are one kind: the search places "a part of kind
// k" and never tells copies apart, so identical parts do not multiply the solutions.
struct Kind {
  std::vector<int> members;  // part indices, ascending
  int size = 0;              // cubies per part
  int mirror = -1;           // kind of the mirror image, or -1 when the set has none
};

// One orientation of a kind as the search uses it. With optimisation 2 off, there is one per
// proper rotation (duplicates kept), as in the source before it threw symmetries out.
struct KindOrientation {
  Cells cells;               // normalized
  int rotation = 0;          // a proper rotation giving cells from the kind's first member
  bool sticking_up = false;  // exactly one cubie in the top layer (optimisation 5)
  // For each member of the kind: the index into orientations(member.cells) with these cells,
  // and a rotation that produces them from that member's cells as given.
  std::vector<int> member_orientation;
  std::vector<int> member_rotation;
};

struct PlacementInfo {
  int kind = 0;
  int orientation = 0;    // index into Expansion::orientations[kind]
  std::vector<int> bits;  // cubicles covered, ascending
  int anchor = 0;         // lowest bit: the cubicle it is tried at
};

// A symmetry as a permutation of bits, with the kind map (mirror kinds for improper ones).
struct BitSymmetry {
  Symmetry symmetry;
  std::vector<int> perm;      // bit -> bit
  std::vector<int> kind_map;  // kind -> kind
  // orientation_map[k][o]: the orientation of kind kind_map[k] that orientation o of kind k
  // turns into, so images of solutions need no geometry at run time.
  std::vector<std::vector<int>> orientation_map;
};

struct Expansion {
  int n = 0;                      // cubicles in the target
  std::vector<Cell> cell_of_bit;  // bit -> target cell
  std::vector<Kind> kinds;
  std::vector<std::vector<KindOrientation>> orientations;  // per kind
  std::vector<PlacementInfo> placements;     // grouped by anchor, then kind, sticking-up first
  std::vector<std::vector<int>> neighbours;  // bit -> face-neighbour bits inside the target
  std::vector<BitSymmetry> symmetries;       // problem_symmetries as bit permutations
  uint64_t rotations_removed = 0;
  uint64_t sticking_up_orientations = 0;
};

// Builds the expansion. The cell order is (z, y, x) unless options.fewest_alternatives_first,
// in which case cubicles covered by fewer placements come first.
// with_orientation_maps fills BitSymmetry::orientation_map, which only orbit expansion with a
// sink needs (it costs more than the rest of the expansion for the cube).
Expansion expand(const Shape& target, const PartSet& parts, const SolverOptions& options,
                 bool with_orientation_maps);

// Kinds of a part set: parts grouped by congruence, with their mirror kinds.
std::vector<Kind> part_kinds(const PartSet& parts);

// problem_symmetries (solver.h) for kinds already computed.
std::vector<Symmetry> target_symmetries(const Shape& target, const std::vector<Kind>& kinds);

}  // namespace somaplan::detail
