// The plan checker's own geometry: rotations, congruence, layers, stability (RULES.md 1 and 6).
// Deliberately independent of geometry.cc, so that a mistake there cannot be shared by the
// planner and its referee; the checker's tests compare the two conventions.
#include <algorithm>
#include <cstdint>
#include <utility>

#include "check_rules.h"

namespace somaplan::check {
namespace {

std::array<Rotation, 24> make_proper_rotations() {
  std::array<Rotation, 24> out{};
  int n = 0;
  int perm[3] = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Rotation r;
      for (int row = 0; row < 3; ++row)
        r.m[row][perm[row]] = static_cast<int8_t>((signs >> row) & 1 ? -1 : 1);
      // Determinant of a signed permutation: the permutation's parity times the signs.
      int det = 1;
      for (int row = 0; row < 3; ++row) det *= r.m[row][perm[row]];
      const int odd = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
      if (odd % 2) det = -det;
      if (det == 1) out[n++] = r;
    }
  } while (std::next_permutation(perm, perm + 3));
  return out;  // the identity permutation with all signs + comes first
}

}  // namespace

namespace {
Rotation compute_quarter_turn(int axis, int q) {
  // One quarter turn about +axis: the other two axes (u, v) in cyclic order go u -> v, v -> -u.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  Rotation one;
  one.m[axis][axis] = 1;
  one.m[v][u] = 1;
  one.m[u][v] = -1;
  Rotation r;
  for (int i = 0; i < 3; ++i) r.m[i][i] = 1;
  for (int i = 0; i < q; ++i) r = product(one, r);
  return r;
}
}  // namespace

Rotation quarter_turn(int axis, int q) {
  static const auto table = [] {
    std::array<std::array<Rotation, 4>, 3> t{};
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 4; ++k) t[a][k] = compute_quarter_turn(a, k);
    return t;
  }();
  return table[axis][((q % 4) + 4) % 4];
}

Rotation product(const Rotation& outer, const Rotation& inner) {
  Rotation r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      int s = 0;
      for (int k = 0; k < 3; ++k) s += outer.m[i][k] * inner.m[k][j];
      r.m[i][j] = static_cast<int8_t>(s);
    }
  return r;
}

const std::array<Rotation, 24>& proper_rotations() {
  static const std::array<Rotation, 24> table = make_proper_rotations();
  return table;
}

Cell unit(FingerAxis a) {
  return a == FingerAxis::x ? Cell{1, 0, 0} : Cell{0, 1, 0};
}

int min_z(const Cells& cells) {
  int z = cells.empty() ? 0 : cells[0].z;
  for (Cell c : cells) z = std::min(z, c.z);
  return z;
}

int max_z(const Cells& cells) {
  int z = cells.empty() ? 0 : cells[0].z;
  for (Cell c : cells) z = std::max(z, c.z);
  return z;
}

bool contains(const Cells& cells, Cell c) {
  return std::find(cells.begin(), cells.end(), c) != cells.end();
}

bool has_duplicates(const Cells& cells) {
  if (cells.size() <= 32) {
    for (size_t i = 0; i < cells.size(); ++i)
      for (size_t j = i + 1; j < cells.size(); ++j)
        if (cells[i] == cells[j]) return true;
    return false;
  }
  Cells copy = cells;
  std::sort(copy.begin(), copy.end());
  return std::adjacent_find(copy.begin(), copy.end()) != copy.end();
}

void normalized(const Cells& cells, Cells& out) {
  out.assign(cells.begin(), cells.end());
  if (out.empty()) return;
  Cell lo = out[0];
  for (Cell c : out) lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
  for (Cell& c : out) c = c - lo;
  std::sort(out.begin(), out.end());
}

bool congruent_to_part(const Cells& part, const Cells& pose, Cells& scratch_a, Cells& scratch_b) {
  (void)scratch_a;
  if (part.size() != pose.size() || part.empty() || has_duplicates(pose)) return false;
  normalized(pose, scratch_b);
  Cell extent{0, 0, 0};
  for (Cell c : scratch_b)
    extent = {std::max(extent.x, c.x), std::max(extent.y, c.y), std::max(extent.z, c.z)};
  // For each rotation: the rotated part's bounding box must have the pose's extent, and then every
  // rotated cell, moved to the origin corner, must be a cell of the pose (both sets have
  // part.size() distinct cells, so inclusion is equality).
  for (const Rotation& r : proper_rotations()) {
    Cell lo = r.apply(part[0]), hi = lo;
    for (Cell c : part) {
      const Cell t = r.apply(c);
      lo = {std::min(lo.x, t.x), std::min(lo.y, t.y), std::min(lo.z, t.z)};
      hi = {std::max(hi.x, t.x), std::max(hi.y, t.y), std::max(hi.z, t.z)};
    }
    if (hi - lo != extent) continue;
    bool all = true;
    for (Cell c : part)
      if (!std::binary_search(scratch_b.begin(), scratch_b.end(), r.apply(c) - lo)) {
        all = false;
        break;
      }
    if (all) return true;
  }
  return false;
}

bool stable_resting(const Cells& cells) {
  if (cells.empty()) return false;
  const int64_t n = static_cast<int64_t>(cells.size());
  const int z0 = min_z(cells);
  // Work in units of 1/(2n) cubit so that the centre of the cubie centres is an integer point:
  // its x is sum(x + 1/2) / n = sum(2x + 1) / (2n).
  int64_t px = 0, py = 0;
  for (Cell c : cells) {
    px += 2 * c.x + 1;
    py += 2 * c.y + 1;
  }
  using Point = std::pair<int64_t, int64_t>;
  // The corners of the lowest layer's squares and their hull, in a stack buffer for the usual
  // small part (the checker runs once per plan in a census of thousands).
  constexpr size_t kSmall = 64;
  size_t bottom = 0;
  for (Cell c : cells) bottom += c.z == z0;
  Point small[3 * kSmall];
  std::vector<Point> large;
  Point* corners = small;
  Point* hull = small + kSmall;
  if (bottom * 4 > kSmall) {
    large.resize(3 * bottom * 4);
    corners = large.data();
    hull = corners + bottom * 4;
  }
  size_t count = 0;
  for (Cell c : cells) {
    if (c.z != z0) continue;
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = 0; dy <= 1; ++dy) corners[count++] = {2 * n * (c.x + dx), 2 * n * (c.y + dy)};
  }
  std::sort(corners, corners + count);
  count = static_cast<size_t>(std::unique(corners, corners + count) - corners);
  auto cross = [](Point o, Point a, Point b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  // Andrew's monotone chain, counter-clockwise, collinear points dropped.
  size_t k = 0;
  for (size_t i = 0; i < count; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], corners[i]) <= 0) --k;
    hull[k++] = corners[i];
  }
  for (size_t i = count - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], corners[i]) <= 0) --k;
    hull[k++] = corners[i];
  }
  const size_t h = k - 1;  // the last point repeats the first
  const Point centre{px, py};
  for (size_t i = 0; i < h; ++i)
    if (cross(hull[i], hull[(i + 1) % h], centre) <= 0) return false;
  return true;
}

// ---- Assemblage ----

Assemblage::Assemblage(const Cells& target, const PartSet& parts) : parts_(&parts) {
  cells_.reserve(target.size());
  for (Cell c : target) cells_.push_back({c, kEmpty});
  top_z_ = check::max_z(target);
  std::sort(cells_.begin(), cells_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

int Assemblage::owner(Cell c) const {
  auto it = std::lower_bound(cells_.begin(), cells_.end(), c,
                             [](const auto& e, Cell v) { return e.first < v; });
  if (it == cells_.end() || it->first != c) return kOutside;
  return it->second;
}

void Assemblage::add(const Cells& cells, int part) {
  for (Cell c : cells) {
    auto it = std::lower_bound(cells_.begin(), cells_.end(), c,
                               [](const auto& e, Cell v) { return e.first < v; });
    if (it == cells_.end() || it->first != c) continue;  // rule 1 refused this before
    it->second = part;
    max_z_ = count_ == 0 ? c.z : std::max(max_z_, c.z);
    ++count_;
  }
}

}  // namespace somaplan::check
