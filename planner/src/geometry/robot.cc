// The work cell: stability on a table (RULES.md 6) and the presentations of the parts (RULES.md 2).
#include "somaplan/geometry/robot.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <utility>

#include "somaplan/core/errors.h"

namespace somaplan {

namespace {

struct Point {
  int64_t x, y;
};

int64_t cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; returns the hull counter-clockwise without collinear points.
std::vector<Point> convex_hull(std::vector<Point> pts) {
  std::sort(pts.begin(), pts.end(),
            [](Point a, Point b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](Point a, Point b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Point> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

int min_z(const Cells& cells) {
  int z = cells.front().z;
  for (const Cell& c : cells) z = std::min(z, c.z);
  return z;
}

int max_z(const Cells& cells) {
  int z = cells.front().z;
  for (const Cell& c : cells) z = std::max(z, c.z);
  return z;
}

int layer_count(const Cells& cells, int z) {
  return static_cast<int>(
      std::count_if(cells.begin(), cells.end(), [z](Cell c) { return c.z == z; }));
}

struct SomaPresentation {
  const char* part;
  const char* location;
  Cells cells;
};

// RULES.md 2, the table of default presentations.
const std::vector<SomaPresentation>& soma_presentations() {
  static const std::vector<SomaPresentation> table = {
      {"vee", "b2", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}},
      {"ell", "b3", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}}},
      {"tee", "b5", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}}},
      {"zed", "b6", {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}}},
      {"fork3", "b4", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
      {"left", "b1", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}},
      {"right", "b7", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}},
  };
  return table;
}

// Whether parts is the Soma set: seven parts with the Soma names, each congruent to its namesake.
bool is_soma_set(const PartSet& parts) {
  if (parts.size() != soma_presentations().size()) return false;
  for (const Part& p : parts) {
    auto it = std::find_if(soma_presentations().begin(), soma_presentations().end(),
                           [&](const SomaPresentation& s) { return p.name == s.part; });
    if (it == soma_presentations().end() || !congruent(p.cells, it->cells)) return false;
  }
  return true;
}

// RULES.md 2 for any part: among the stable poses, one with an isolated cubie up (top layer of
// one cubie, more than one layer) if any, else one of more than one layer with the fewest top
// cubies, else (a flat part) any stable pose. Ties: the most cubies on the table (the steadiest
// pose; this reproduces the Soma table), then the first orientation in geometry.h's order.
Cells default_pose(const Part& part) {
  const Cells* best = nullptr;
  std::array<int, 3> best_key{};
  std::vector<Orientation> os = orientations(part.cells);
  for (const Orientation& o : os) {
    if (!stable_on_table(o.cells)) continue;
    int top = max_z(o.cells);
    int top_n = layer_count(o.cells, top), bottom_n = layer_count(o.cells, 0);
    bool layered = top > 0;
    // Lower key is better: [0] class (0 isolated-up, 1 layered, 2 flat), [1] top cubies,
    // [2] minus bottom cubies.
    std::array<int, 3> key{layered ? (top_n == 1 ? 0 : 1) : 2, top_n, -bottom_n};
    if (!best || key < best_key) {
      best = &o.cells;
      best_key = key;
    }
  }
  if (!best)
    throw InputError("no_stable_pose", "parts." + part.name,
                     "part '" + part.name + "' has no stable pose on a table (RULES.md 6)");
  return *best;
}

}  // namespace

bool stable_on_table(const Cells& cells) {
  if (cells.empty()) return false;
  int z0 = min_z(cells);
  // Work in units of 1/(2n) cubit so that the centre of the cubie centres is an integer point.
  const int64_t n = static_cast<int64_t>(cells.size());
  int64_t cx = 0, cy = 0;
  for (const Cell& c : cells) {
    cx += 2 * c.x + 1;
    cy += 2 * c.y + 1;
  }
  // centre = (cx / 2n, cy / 2n); scale every corner by 2n.
  std::vector<Point> corners;
  for (const Cell& c : cells) {
    if (c.z != z0) continue;
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = 0; dy <= 1; ++dy) corners.push_back({2 * n * (c.x + dx), 2 * n * (c.y + dy)});
  }
  std::vector<Point> hull = convex_hull(corners);
  if (hull.size() < 3) return false;
  Point centre{cx, cy};
  for (size_t i = 0; i < hull.size(); ++i) {
    // Strictly inside: strictly left of every counter-clockwise edge.
    if (cross(hull[i], hull[(i + 1) % hull.size()], centre) <= 0) return false;
  }
  return true;
}

Layout default_layout(const PartSet& parts) {
  Layout layout;
  if (is_soma_set(parts)) {
    for (const Part& p : parts) {
      for (const SomaPresentation& s : soma_presentations()) {
        if (p.name == s.part) layout.push_back({p.name, s.location, s.cells});
      }
    }
    return layout;
  }
  for (size_t i = 0; i < parts.size(); ++i) {
    std::string location = "b";  // appended: "b" + std::string trips GCC 12's -Wrestrict
    location += std::to_string(i + 1);
    layout.push_back({parts[i].name, std::move(location), default_pose(parts[i])});
  }
  return layout;
}

void validate_layout(const Layout& layout, const PartSet& parts) {
  std::map<std::string, int> seen;
  for (size_t i = 0; i < layout.size(); ++i) {
    const Presentation& pr = layout[i];
    std::string where = "layout[" + std::to_string(i) + "]";
    auto part =
        std::find_if(parts.begin(), parts.end(), [&](const Part& p) { return p.name == pr.part; });
    if (part == parts.end())
      throw InputError("unknown_part", where,
                       "presentation of '" + pr.part + "', which is not in the part set");
    if (seen.count(pr.part))
      throw InputError("duplicate_presentation", where,
                       "part '" + pr.part + "' is presented twice (also at layout[" +
                           std::to_string(seen[pr.part]) + "])");
    seen[pr.part] = static_cast<int>(i);
    if (pr.cells.empty() || sorted(pr.cells).size() != pr.cells.size() ||
        !congruent(sorted(pr.cells), part->cells))
      throw InputError(
          "not_congruent", where,
          "presented cells of part '" + pr.part + "' are not the part rotated and translated");
    if (min_z(pr.cells) != 0)
      throw InputError("not_on_table", where,
                       "presented part '" + pr.part + "' does not rest on z = 0 (lowest z is " +
                           std::to_string(min_z(pr.cells)) + ")");
    if (!stable_on_table(pr.cells))
      throw InputError("unstable_presentation", where,
                       "presented part '" + pr.part +
                           "' is not stable on the table (RULES.md 6: the centre of its cubies "
                           "must lie strictly inside its footprint's convex hull)");
  }
  for (const Part& p : parts) {
    if (!seen.count(p.name))
      throw InputError("missing_presentation", "layout",
                       "part '" + p.name + "' has no presentation");
  }
}

}  // namespace somaplan
