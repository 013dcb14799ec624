// The last part's push, released and pushed: rest and stability along the way (displaced_pose.h).
#include "displaced_pose.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace somaplan::detail {

namespace {

// Steps of the push checked: the displaced pose (0), then each sixteenth of a cubit on the way.
constexpr int kSteps = 16;

struct Point {
  int64_t x = 0, y = 0;
};

int64_t cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Whether c is strictly inside the convex hull of pts (monotone chain; collinear points dropped).
bool strictly_inside_hull(std::vector<Point> pts, Point c) {
  std::sort(pts.begin(), pts.end(),
            [](Point a, Point b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](Point a, Point b) { return a.x == b.x && a.y == b.y; }),
            pts.end());
  if (pts.size() < 3) return false;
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
  if (hull.size() < 3) return false;
  for (size_t i = 0; i < hull.size(); ++i)
    if (cross(hull[i], hull[(i + 1) % hull.size()], c) <= 0) return false;
  return true;
}

}  // namespace

bool push_settles(const Cells& final_cells, Cell shift, const std::function<bool(Cell)>& rests_on) {
  const int64_t n = static_cast<int64_t>(final_cells.size());
  if (n == 0) return false;
  // Units of 1/(2 n kSteps) cubit: every corner and the centre of the cubie centres are integers.
  const int64_t unit = 2 * n * kSteps;
  std::vector<bool> rests_start(n), rests_end(n);
  int64_t sx = 0, sy = 0;  // sums of the displaced cells' coordinates
  for (int64_t i = 0; i < n; ++i) {
    const Cell f = final_cells[i];
    rests_start[i] = rests_on(f + shift);
    rests_end[i] = rests_on(f);
    sx += f.x + shift.x;
    sy += f.y + shift.y;
  }
  std::vector<Point> corners;
  for (int k = 0; k < kSteps; ++k) {
    // At k/kSteps of the push each cubie has moved that far from its displaced cell toward its
    // final cell (shift is displaced minus final).
    const int64_t mx = -2 * n * k * shift.x, my = -2 * n * k * shift.y;
    const Point centre{2 * kSteps * sx + n * kSteps + mx, 2 * kSteps * sy + n * kSteps + my};
    corners.clear();
    for (int64_t i = 0; i < n; ++i) {
      const Cell f = final_cells[i];
      const Cell d = f + shift;
      const int64_t x0 = unit * d.x + mx, y0 = unit * d.y + my;  // the moving cubie's square
      // The columns under it: where it started (d) and where it goes (f).
      for (int end = 0; end < 2; ++end) {
        if (!(end ? rests_end[i] : rests_start[i])) continue;
        const Cell col = end ? f : d;
        const int64_t lx = std::max(x0, unit * col.x),
                      hx = std::min(x0 + unit, unit * col.x + unit);
        const int64_t ly = std::max(y0, unit * col.y),
                      hy = std::min(y0 + unit, unit * col.y + unit);
        if (lx >= hx || ly >= hy) continue;  // touching along an edge holds nothing up
        for (int64_t x : {lx, hx})
          for (int64_t y : {ly, hy}) corners.push_back({x, y});
      }
    }
    // No square rests: the part falls a cubit or more (beyond the drop allowance) and lands a
    // layer too low for the push. Too few or too one-sided: it topples.
    if (!strictly_inside_hull(corners, centre)) return false;
  }
  return true;
}

int drop_unsettled_pushes(SolutionModel* m) {
  int dropped = 0;
  for (PartEntry& e : m->parts) {
    const auto unsettled = [](const PutOption& o) { return !o.settles; };
    const auto at = std::remove_if(e.push.begin(), e.push.end(), unsettled);
    dropped += static_cast<int>(e.push.end() - at);
    e.push.erase(at, e.push.end());
  }
  return dropped;
}

}  // namespace somaplan::detail
