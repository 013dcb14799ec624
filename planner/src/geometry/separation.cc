#include "somaplan/geometry/separation.h"

#include <set>
#include <vector>

namespace somaplan {

std::optional<Separation> separation(const Cells& cells) {
  if (cells.empty() || face_connected(cells)) return std::nullopt;
  // A flood fill from cells[0] to name a cell of another piece and count the cells apart.
  const std::set<Cell> all(cells.begin(), cells.end());
  std::set<Cell> reached = {cells[0]};
  std::vector<Cell> frontier = {cells[0]};
  static constexpr Cell kSteps[] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  while (!frontier.empty()) {
    const Cell c = frontier.back();
    frontier.pop_back();
    for (Cell step : kSteps) {
      const Cell n = c + step;
      if (all.count(n) && reached.insert(n).second) frontier.push_back(n);
    }
  }
  for (Cell c : cells)
    if (!reached.count(c)) return Separation{c, all.size() - reached.size()};
  return std::nullopt;
}

}  // namespace somaplan
