// Stability while the pads close (closing_pads.h).
#include "closing_pads.h"

#include <algorithm>
#include <set>
#include <vector>

#include "displaced_pose.h"

namespace somaplan::detail {

bool pads_close_stably(const Shape& target, const Solution& s, const Pads& pads, double pad_cubits,
                       int* unstable, bool* too_many) {
  if (unstable) *unstable = -1;
  if (too_many) *too_many = false;
  if (pads.cycle) return true;  // not assemblable anyway
  const int table_z = bounding_box(target.cells).min.z;
  const int n = static_cast<int>(s.parts.size());
  for (int p = 0; p < n; ++p) {
    const Cells& cells = s.parts[p].cells;
    std::set<Cell> own(cells.begin(), cells.end());
    std::vector<Cell> bottom;
    for (const Cell& c : cells)
      if (!own.count(Cell{c.x, c.y, c.z - 1})) bottom.push_back(c);
    // The parts p's bottom squares could rest on, whatever the offsets.
    std::vector<int> near = {p};
    for (int q = 0; q < n; ++q) {
      if (q == p) continue;
      bool under = false;
      for (const Cell& b : bottom)
        for (const Cell& c : s.parts[q].cells)
          under = under || (c.z == b.z - 1 && std::abs(c.x - b.x) <= 1 && std::abs(c.y - b.y) <= 1);
      if (under) near.push_back(q);
    }
    for (int axis = 0; axis < 2; ++axis) {
      // Closing a part with no pad along the axis moves nothing: only the parts with one make
      // different combinations (movable[j] is the index in near of the j-th such part).
      std::vector<size_t> movable;
      for (size_t k = 0; k < near.size(); ++k)
        if ((axis == 0 ? pads.x[near[k]] : pads.y[near[k]]) != 0) movable.push_back(k);
      // Beyond the bound the combinations are not enumerated (pentacubes stay far below it):
      // unchecked, the solution is refused, not accepted.
      if (movable.size() > kMaxPaddedNear) {
        if (unstable) *unstable = p;
        if (too_many) *too_many = true;
        return false;
      }
      std::vector<uint8_t> closed(near.size());  // closed[k]: near[k] at no offset along axis
      for (uint32_t subset = 0; subset < (1u << movable.size()); ++subset) {
        for (size_t j = 0; j < movable.size(); ++j) closed[movable[j]] = (subset >> j) & 1u;
        auto offset = [&](size_t k, int along) {
          const int q = near[k];
          const int pad = along == 0 ? pads.x[q] : pads.y[q];
          if (along == axis) return closed[k] ? 0.0 : pad * pad_cubits;
          return along < axis ? 0.0 : pad * pad_cubits;  // x closed in the y phase
        };
        const double ox = offset(0, 0), oy = offset(0, 1);
        std::vector<Square> contacts;
        double cx = 0, cy = 0;
        for (const Cell& c : cells) {
          cx += (c.x + ox + 0.5) / cells.size();
          cy += (c.y + oy + 0.5) / cells.size();
        }
        for (const Cell& b : bottom) {
          const Square q{b.x + ox, b.y + oy, b.x + ox + 1, b.y + oy + 1};
          if (b.z == table_z) {
            contacts.push_back(q);
            continue;
          }
          for (size_t k = 1; k < near.size(); ++k) {
            const double sx = offset(k, 0), sy = offset(k, 1);
            for (const Cell& c : s.parts[near[k]].cells) {
              if (c.z != b.z - 1) continue;
              const Square t{c.x + sx, c.y + sy, c.x + sx + 1, c.y + sy + 1};
              const Square clip{std::max(q.x0, t.x0), std::max(q.y0, t.y0), std::min(q.x1, t.x1),
                                std::min(q.y1, t.y1)};
              if (clip.x1 - clip.x0 > 1e-9 && clip.y1 - clip.y0 > 1e-9) contacts.push_back(clip);
            }
          }
        }
        if (!rests_stably(contacts, cx, cy)) {
          if (unstable) *unstable = p;
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace somaplan::detail
