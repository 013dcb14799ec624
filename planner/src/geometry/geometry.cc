#include "somaplan/geometry/geometry.h"

#include <algorithm>
#include <cassert>
#include <set>

namespace somaplan {

std::string to_string(Cell c) {
  // Appended piecewise: GCC 12 warns -Wrestrict (a false positive) on "(" + std::string.
  std::string out = "(";
  out += std::to_string(c.x);
  out += ',';
  out += std::to_string(c.y);
  out += ',';
  out += std::to_string(c.z);
  out += ')';
  return out;
}

int Rotation::determinant() const {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

namespace {

// Every signed permutation matrix, proper ones first. Within each half the order is that of the
// permutation (lexicographic) then the signs (+ before -), which puts the identity first.
std::array<Rotation, kAllRotations> make_rotations() {
  std::array<Rotation, kAllRotations> out{};
  int proper = 0, improper = kProperRotations;
  std::array<int, 3> perm = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Rotation r;
      for (int row = 0; row < 3; ++row) {
        r.m[row][perm[row]] = (signs >> row & 1) ? -1 : 1;
      }
      if (r.proper()) {
        out[proper++] = r;
      } else {
        out[improper++] = r;
      }
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  assert(proper == kProperRotations && improper == kAllRotations);
  return out;
}

}  // namespace

const std::array<Rotation, kAllRotations>& all_rotations() {
  static const std::array<Rotation, kAllRotations> table = make_rotations();
  return table;
}

int rotation_index(const Rotation& r) {
  const auto& all = all_rotations();
  for (int i = 0; i < kAllRotations; ++i) {
    if (all[i] == r) return i;
  }
  return -1;
}

Rotation compose(const Rotation& outer, const Rotation& inner) {
  Rotation r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      int s = 0;
      for (int k = 0; k < 3; ++k) s += outer.m[i][k] * inner.m[k][j];
      r.m[i][j] = static_cast<int8_t>(s);
    }
  }
  return r;
}

Rotation inverse(const Rotation& r) {
  Rotation t;  // orthogonal: the inverse is the transpose
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.m[i][j] = r.m[j][i];
  }
  return t;
}

Rotation axis_turn(int axis, int quarter_turns) {
  int q = ((quarter_turns % 4) + 4) % 4;
  // One +90 degree turn about each axis, right-hand rule.
  Rotation step;
  const int a = axis, b = (axis + 1) % 3, c = (axis + 2) % 3;
  step.m[a][a] = 1;
  step.m[b][c] = -1;  // c -> b
  step.m[c][b] = 1;   // b -> c
  Rotation r = all_rotations()[0];
  for (int i = 0; i < q; ++i) r = compose(step, r);
  return r;
}

Cells sorted(Cells cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

Cells translate(const Cells& cells, Cell by) {
  Cells out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(c + by);
  std::sort(out.begin(), out.end());
  return out;
}

Cells rotate(const Cells& cells, const Rotation& r) {
  Cells out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(r.apply(c));
  std::sort(out.begin(), out.end());
  return out;
}

Box bounding_box(const Cells& cells) {
  assert(!cells.empty());
  Box b{cells[0], cells[0]};
  for (Cell c : cells) {
    b.min = {std::min(b.min.x, c.x), std::min(b.min.y, c.y), std::min(b.min.z, c.z)};
    b.max = {std::max(b.max.x, c.x), std::max(b.max.y, c.y), std::max(b.max.z, c.z)};
  }
  return b;
}

Cells normalize(const Cells& cells) {
  if (cells.empty()) return {};
  return sorted(translate(cells, -bounding_box(cells).min));
}

bool face_connected(const Cells& cells) {
  if (cells.empty()) return false;
  const Cells all = sorted(cells);
  std::vector<bool> seen(all.size(), false);
  std::vector<size_t> stack = {0};
  seen[0] = true;
  size_t reached = 1;
  static constexpr Cell kFaces[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  while (!stack.empty()) {
    const Cell c = all[stack.back()];
    stack.pop_back();
    for (Cell d : kFaces) {
      auto it = std::lower_bound(all.begin(), all.end(), c + d);
      if (it == all.end() || *it != c + d) continue;
      const size_t i = static_cast<size_t>(it - all.begin());
      if (!seen[i]) {
        seen[i] = true;
        ++reached;
        stack.push_back(i);
      }
    }
  }
  return reached == all.size();
}

std::vector<Orientation> orientations(const Cells& part) {
  std::vector<Orientation> out;
  const auto& rots = all_rotations();
  for (int r = 0; r < kProperRotations; ++r) {
    Cells cells = normalize(rotate(part, rots[r]));
    auto same = std::find_if(out.begin(), out.end(),
                             [&](const Orientation& o) { return o.cells == cells; });
    if (same != out.end()) {
      same->rotations.push_back(r);
    } else {
      out.push_back({std::move(cells), {r}});
    }
  }
  return out;
}

bool congruent(const Cells& a, const Cells& b) {
  if (a.size() != b.size()) return false;
  const Cells nb = normalize(b);
  const auto& rots = all_rotations();
  for (int r = 0; r < kProperRotations; ++r) {
    if (normalize(rotate(a, rots[r])) == nb) return true;
  }
  return false;
}

bool mirror_congruent(const Cells& a, const Cells& b) {
  if (congruent(a, b)) return false;
  return congruent(rotate(a, all_rotations()[kProperRotations]), b);
}

}  // namespace somaplan
