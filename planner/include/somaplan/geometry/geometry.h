// Geometry of polycubes: cells, the 48 signed-permutation rotations, normalisation, orientations.
//
// Contract: a Cells value that has passed through normalize() or sorted() is sorted ascending by
// (z, y, x) and duplicate-free; every function here that returns Cells returns them sorted.
// Nothing here allocates global state; all_rotations() is a constant table.
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <string>
#include <vector>

namespace somaplan {

// One cell of the integer grid, z up. A cell holds one cubie (in a part) or is a cubicle (of a
// target or assemblage).
struct Cell {
  int x = 0, y = 0, z = 0;

  // Order by z, then y, then x: bottom layer first, matching the layered text format.
  friend constexpr std::strong_ordering operator<=>(const Cell& a, const Cell& b) {
    if (auto c = a.z <=> b.z; c != 0) return c;
    if (auto c = a.y <=> b.y; c != 0) return c;
    return a.x <=> b.x;
  }
  friend constexpr bool operator==(const Cell&, const Cell&) = default;
  friend constexpr Cell operator+(Cell a, Cell b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Cell operator-(Cell a, Cell b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Cell operator-(Cell a) { return {-a.x, -a.y, -a.z}; }
};

using Cells = std::vector<Cell>;

std::string to_string(Cell c);  // "(x,y,z)"

// A rotation of the grid: a signed permutation matrix. Index 0..23 are the proper rotations
// (det +1; index 0 is the identity), 24..47 the improper ones (det -1).
struct Rotation {
  std::array<std::array<int8_t, 3>, 3> m{};

  constexpr Cell apply(Cell c) const {
    return {m[0][0] * c.x + m[0][1] * c.y + m[0][2] * c.z,
            m[1][0] * c.x + m[1][1] * c.y + m[1][2] * c.z,
            m[2][0] * c.x + m[2][1] * c.y + m[2][2] * c.z};
  }
  int determinant() const;
  bool proper() const { return determinant() == 1; }
  friend bool operator==(const Rotation&, const Rotation&) = default;
};

inline constexpr int kProperRotations = 24;
inline constexpr int kAllRotations = 48;

// The 48 rotations, proper first, identity at index 0. The order is fixed for the life of the
// program (indices are stored in plans and solutions).
const std::array<Rotation, kAllRotations>& all_rotations();

int rotation_index(const Rotation& r);  // -1 if r is not a signed permutation
Rotation compose(const Rotation& outer, const Rotation& inner);  // outer after inner
Rotation inverse(const Rotation& r);

// Quarter turns about a positive axis by the right-hand rule: quarter_turns = 1 is +90 degrees.
// axis is 0 (x), 1 (y) or 2 (z).
Rotation axis_turn(int axis, int quarter_turns);

Cells sorted(Cells cells);  // sorts and removes duplicates
Cells translate(const Cells& cells, Cell by);
Cells rotate(const Cells& cells, const Rotation& r);  // about the origin; result sorted

struct Box {
  Cell min, max;  // inclusive corners
};
Box bounding_box(const Cells& cells);  // cells must be non-empty

// Translate so the bounding box's minimum corner is the origin, and sort.
Cells normalize(const Cells& cells);

// Whether every cell can be reached from every other through shared faces.
bool face_connected(const Cells& cells);

// A distinct orientation of a part: its normalized cells under some proper rotation, and every
// proper rotation that gives the same cell set (the part's equivalent rotations for this
// orientation). rotations is sorted ascending and rotations[0] is the canonical one.
struct Orientation {
  Cells cells;
  std::vector<int> rotations;
};

// The distinct orientations of a part under the 24 proper rotations, each with its set of
// equivalent rotations. Their rotation sets partition 0..23. Order: by the lowest rotation index
// that produces each orientation (so orientation 0 is the part as given, normalized).
std::vector<Orientation> orientations(const Cells& part);

// Whether b is a, rotated (proper rotations only) and translated.
bool congruent(const Cells& a, const Cells& b);

// Whether a and b are mirror images (b is congruent to a reflected) and not congruent.
bool mirror_congruent(const Cells& a, const Cells& b);

}  // namespace somaplan
