// Spacing pads: longest paths in the touching relation, with cycle detection (see pads.h).
#include "pads.h"

#include <algorithm>
#include <bit>

namespace somaplan::detail {

namespace {

// Offsets along one axis, or false on a cycle. below[p]: the parts touching p's -axis faces.
bool longest_paths(const std::vector<std::vector<int>>& below, std::vector<int>* offset) {
  const int n = static_cast<int>(below.size());
  enum Mark { unseen, open, done };
  std::vector<Mark> mark(n, unseen);
  offset->assign(n, 0);
  // Iterative depth-first search; a part met again while open closes a cycle.
  for (int root = 0; root < n; ++root) {
    if (mark[root] != unseen) continue;
    std::vector<std::pair<int, size_t>> stack{{root, 0}};
    mark[root] = open;
    while (!stack.empty()) {
      auto& [p, next] = stack.back();
      if (next < below[p].size()) {
        int q = below[p][next++];
        if (mark[q] == open) return false;
        if (mark[q] == unseen) {
          mark[q] = open;
          stack.push_back({q, 0});
        }
        continue;
      }
      int off = 0;
      for (int q : below[p]) off = std::max(off, (*offset)[q] + 1);
      (*offset)[p] = off;
      mark[p] = done;
      stack.pop_back();
    }
  }
  return true;
}

}  // namespace

Pads pad_offsets(const std::vector<Cells>& parts) {
  if (parts.empty()) return {};
  // Which part holds each cell, over the bounding box widened by one cell in x and y.
  Cell lo = parts.front().front(), hi = lo;
  for (const Cells& p : parts)
    for (const Cell& c : p) {
      lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
      hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
    }
  lo = lo - Cell{1, 1, 0};
  const int nx = hi.x - lo.x + 1, ny = hi.y - lo.y + 1, nz = hi.z - lo.z + 1;
  std::vector<int> grid(static_cast<size_t>(nx) * ny * nz, -1);
  auto at = [&](Cell c) -> int& {
    return grid[(static_cast<size_t>(c.z - lo.z) * ny + (c.y - lo.y)) * nx + (c.x - lo.x)];
  };
  for (size_t i = 0; i < parts.size(); ++i)
    for (const Cell& c : parts[i]) at(c) = static_cast<int>(i);
  Pads pads;
  for (int axis = 0; axis < 2; ++axis) {
    Cell step = axis == 0 ? Cell{1, 0, 0} : Cell{0, 1, 0};
    std::vector<std::vector<int>> below(parts.size());
    for (size_t i = 0; i < parts.size(); ++i) {
      for (const Cell& c : parts[i]) {
        int q = at(c - step);  // c - step is inside the widened box
        if (q < 0 || q == static_cast<int>(i)) continue;
        auto& b = below[i];
        if (std::find(b.begin(), b.end(), q) == b.end()) b.push_back(q);
      }
    }
    if (!longest_paths(below, axis == 0 ? &pads.x : &pads.y)) {
      pads.cycle = true;
      pads.x.clear();
      pads.y.clear();
      return pads;
    }
  }
  return pads;
}

Pads pad_offsets(const std::vector<uint64_t>& below_x, const std::vector<uint64_t>& below_y) {
  Pads pads;
  for (int axis = 0; axis < 2; ++axis) {
    const std::vector<uint64_t>& masks = axis == 0 ? below_x : below_y;
    std::vector<std::vector<int>> below(masks.size());
    for (size_t i = 0; i < masks.size(); ++i)
      for (uint64_t m = masks[i]; m; m &= m - 1) below[i].push_back(std::countr_zero(m));
    if (!longest_paths(below, axis == 0 ? &pads.x : &pads.y)) {
      pads.cycle = true;
      pads.x.clear();
      pads.y.clear();
      return pads;
    }
  }
  return pads;
}

}  // namespace somaplan::detail
