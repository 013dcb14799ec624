// The puts replayed at the padded poses: face contacts with no pad (padded_clearance.h).
#include "padded_clearance.h"

#include <algorithm>
#include <bit>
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

// Every cubie by column, where it stands: a flat grid of columns over the solution's bounding
// box, each column's cubies contiguous in standing_ (a std::map of columns, built for every
// solution, was most of Bedlam's plan search).
class Columns {
 public:
  Columns(const Solution& s, const Pads& pads, double pad_cubits) {
    bool first = true;
    for (const PlacedPart& p : s.parts)
      for (const Cell& c : p.cells) {
        if (first) lo_x_ = hi_x_ = c.x, lo_y_ = hi_y_ = c.y, first = false;
        lo_x_ = std::min(lo_x_, c.x), hi_x_ = std::max(hi_x_, c.x);
        lo_y_ = std::min(lo_y_, c.y), hi_y_ = std::max(hi_y_, c.y);
      }
    nx_ = hi_x_ - lo_x_ + 1;
    start_.assign(static_cast<size_t>(nx_) * (hi_y_ - lo_y_ + 1) + 1, 0);
    for (const PlacedPart& p : s.parts)
      for (const Cell& c : p.cells) ++start_[index(c.x, c.y) + 1];
    for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    standing_.resize(start_.back());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t q = 0; q < s.parts.size(); ++q)
      for (const Cell& c : s.parts[q].cells)
        standing_[fill[index(c.x, c.y)]++] = {
            static_cast<int>(q), c.z, c.x + pads.x[q] * pad_cubits, c.y + pads.y[q] * pad_cubits};
    // Highest first in each column: a scan for the cubies at or above a level stops early.
    for (size_t i = 0; i + 1 < start_.size(); ++i)
      std::sort(standing_.begin() + start_[i], standing_.begin() + start_[i + 1],
                [](const Standing& a, const Standing& b) { return a.z > b.z; });
  }
  // The cubies of column (x, y); empty outside the grid.
  std::pair<const Standing*, const Standing*> at(int x, int y) const {
    if (x < lo_x_ || x > hi_x_ || y < lo_y_ || y > hi_y_) return {nullptr, nullptr};
    const size_t i = index(x, y);
    return {standing_.data() + start_[i], standing_.data() + start_[i + 1]};
  }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y - lo_y_) * nx_ + (x - lo_x_); }
  int lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0, nx_ = 1;
  std::vector<int> start_;
  std::vector<Standing> standing_;
};

}  // namespace

int add_padded_conflicts(const Solution& s, const Pads& pads, double pad_cubits, SolutionModel* m) {
  if (pads.cycle) return 0;  // not assemblable anyway
  const Columns columns(s, pads, pad_cubits);
  // The parts a square of part p at cell c (moved by p's pads) conflicts with. across: the axis
  // along which a finger cell's overlap counts (0 x, 1 y), or -1 for a cubie (both count).
  auto conflicts = [&](int p, Cell c, int across) {
    const double x0 = c.x + pads.x[p] * pad_cubits, y0 = c.y + pads.y[p] * pad_cubits;
    PartMask mask = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        // A finger cell meets only the columns beside it across the fingers (below).
        if (across >= 0 && (across == 0 ? dx : dy) == 0) continue;
        const auto [begin, end] = columns.at(c.x + dx, c.y + dy);
        for (const Standing* it = begin; it != end && it->z >= c.z; ++it) {
          const Standing& e = *it;
          if (e.part == p) continue;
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
    // The part's own cubies where they are put down, by shift (0 straight; else the push's,
    // one cell along x or y): computed on first use.
    PartMask cubies[5] = {};
    bool known[5] = {};
    auto cubie_conflicts = [&](Cell shift) {
      const int k = shift.x != 0 ? 1 + (shift.x > 0) : shift.y != 0 ? 3 + (shift.y > 0) : 0;
      if (!known[k])
        for (const Cell& c : f) cubies[k] |= conflicts(p, c + shift, -1);
      known[k] = true;
      return cubies[k];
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
