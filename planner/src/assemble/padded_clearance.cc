// The puts replayed at the padded poses: face contacts with no pad (padded_clearance.h).
#include "padded_clearance.h"

#include <algorithm>
#include <bit>
#include <map>
#include <utility>
#include <vector>

namespace somaplan::detail {

namespace {

// Contacts thinner than this (cubits) are round-off.
constexpr double kEps = 1e-9;

// A cubie of the solution where it stands: its part, level and square seen from above.
struct Standing {
  int part = 0;
  int z = 0;
  double x0 = 0, y0 = 0;  // the square is [x0, x0 + 1] x [y0, y0 + 1]
};

double overlap(double a0, double b0) {  // of [a0, a0 + 1] and [b0, b0 + 1]; < 0: a gap
  return std::min(a0, b0) + 1 - std::max(a0, b0);
}

}  // namespace

int add_padded_conflicts(const Solution& s, const Pads& pads, double pad_cubits, SolutionModel* m) {
  if (pads.cycle) return 0;  // not assemblable anyway
  // Every cubie by column, where it stands.
  std::map<std::pair<int, int>, std::vector<Standing>> columns;
  for (size_t q = 0; q < s.parts.size(); ++q)
    for (const Cell& c : s.parts[q].cells)
      columns[{c.x, c.y}].push_back(
          {static_cast<int>(q), c.z, c.x + pads.x[q] * pad_cubits, c.y + pads.y[q] * pad_cubits});
  // The parts a square of part p at cell c (moved by p's pads) conflicts with. across: the axis
  // along which a finger cell's overlap counts (0 x, 1 y), or -1 for a cubie (both count).
  auto conflicts = [&](int p, Cell c, int across) {
    const double x0 = c.x + pads.x[p] * pad_cubits, y0 = c.y + pads.y[p] * pad_cubits;
    PartMask mask = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        auto it = columns.find({c.x + dx, c.y + dy});
        if (it == columns.end()) continue;
        for (const Standing& e : it->second) {
          if (e.part == p || e.z < c.z) continue;
          const double ox = overlap(x0, e.x0), oy = overlap(y0, e.y0);
          bool hit;
          if (across < 0 && e.z == c.z)  // a cubie in its layer: face to face with no pad
            hit = (ox > kEps && oy > -kEps) || (oy > kEps && ox > -kEps);
          else if (across < 0)  // passing a higher layer on the way down: into it
            hit = ox > kEps && oy > kEps;
          else  // a finger cell: a neighbour beside it, across the fingers, reaching into it
            hit = (across == 0 ? dx : dy) != 0 && ox > kEps && oy > kEps;
          if (hit) mask |= PartMask{1} << e.part;
        }
      }
    return mask;
  };
  int added = 0;
  for (int p = 0; p < m->n; ++p) {
    const Cells& f = s.parts[p].cells;
    PartEntry& e = m->parts[p];
    // The part's own cubies where they are put down, by shift (0 straight; else the push's).
    std::map<std::pair<int, int>, PartMask> cubies;
    auto cubie_conflicts = [&](Cell shift) {
      auto [it, fresh] = cubies.try_emplace({shift.x, shift.y}, 0);
      if (fresh)
        for (const Cell& c : f) it->second |= conflicts(p, c + shift, -1);
      return it->second;
    };
    auto add = [&](PutOption& o, Cell shift) {
      const Cell ax = o.grasp.axis == FingerAxis::x ? Cell{1, 0, 0} : Cell{0, 1, 0};
      // Across the fingers: y for fingers along x, x for fingers along y.
      const int across = o.grasp.axis == FingerAxis::x ? 1 : 0;
      const Cell g = o.grasp.cubie + shift;
      PartMask mask =
          cubie_conflicts(shift) | conflicts(p, g + ax, across) | conflicts(p, g - ax, across);
      added += std::popcount(mask & ~o.fingers);
      o.fingers |= mask;
    };
    for (PutOption& o : e.straight) add(o, Cell{0, 0, 0});
    for (PutOption& o : e.push) {
      const Cell shift = o.grasp.axis == FingerAxis::x ? Cell{o.push, 0, 0} : Cell{0, o.push, 0};
      add(o, shift);
    }
  }
  return added;
}

}  // namespace somaplan::detail
