// Parts, part sets and targets: the nouns of the problem.
#pragma once

#include <string>
#include <vector>

#include "somaplan/geometry/geometry.h"

namespace somaplan {

// A part: a named, face-connected polycube. cells are normalized (see geometry.h).
struct Part {
  std::string name;
  Cells cells;
};

using PartSet = std::vector<Part>;

// A target (intended assembly): the cells the parts must fill exactly. Its lowest layer stands
// on the table. cells are sorted but not necessarily normalized (the caller's coordinates are
// kept so that plans speak the user's frame).
struct Shape {
  std::string name;
  Cells cells;
};

// The seven Soma parts of RULES.md section 1, in the order of that table:
// vee, ell, tee, zed, fork3, left, right.
PartSet soma_parts();

int volume(const PartSet& parts);

// For each part, the index of its mirror image in the set, or -1 when the set holds none.
// A part that is its own mirror image maps to itself. Used by symmetry classes: a reflection
// of the target is a symmetry of the problem only when every part has a mirror in the set.
std::vector<int> mirror_partners(const PartSet& parts);

// Validates a part set and a target against each other. Throws InputError naming the part or
// cell: empty set, duplicate part names, empty or disconnected part, duplicate cells, volume
// mismatch, more than max_cells cells.
void validate(const Shape& target, const PartSet& parts, int max_cells);

inline constexpr int kDefaultMaxCells = 512;

// No polycube puzzle comes near this; it keeps every coordinate sum far from overflow. The
// parsers (input/io.h) refuse a coordinate beyond it before storing a cell.
inline constexpr int kMaxCoordinate = 1000;

}  // namespace somaplan
