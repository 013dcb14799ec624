// The last part's push, released and pushed: rest and stability along the way (displaced_pose.h).
#include "displaced_pose.h"

#include <algorithm>
#include <cmath>

namespace somaplan::detail {

namespace {

// Steps of the push checked: the displaced pose (0), then each sixteenth of a cubit on the way.
constexpr int kSteps = 16;
// Overlaps and hull sides thinner than this (cubits) hold nothing: round-off, not contact.
constexpr double kEps = 1e-9;

struct Point {
  double x = 0, y = 0;
};

double cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Whether c is strictly inside the convex hull of pts (monotone chain).
bool strictly_inside_hull(std::vector<Point> pts, Point c) {
  std::sort(pts.begin(), pts.end(),
            [](Point a, Point b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (pts.size() < 3) return false;
  std::vector<Point> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= kEps) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= kEps) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return false;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Point a = hull[i], b = hull[(i + 1) % hull.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (cross(a, b, c) <= kEps * len) return false;
  }
  return true;
}

}  // namespace

bool rests_stably(const std::vector<Square>& contacts, double cx, double cy) {
  std::vector<Point> corners;
  for (const Square& q : contacts)
    for (double x : {q.x0, q.x1})
      for (double y : {q.y0, q.y1}) corners.push_back({x, y});
  return strictly_inside_hull(std::move(corners), {cx, cy});
}

bool push_settles(const Cells& final_cells, Cell shift, double pad_x, double pad_y,
                  const Supports& supports) {
  const size_t n = final_cells.size();
  if (n == 0) return false;
  std::vector<Point> corners;
  for (int k = 0; k < kSteps; ++k) {
    // At k/kSteps of the push each cubie has moved that far from its displaced cell toward its
    // final cell (shift is displaced minus final).
    const double along = 1.0 - static_cast<double>(k) / kSteps;
    const double ox = pad_x + along * shift.x, oy = pad_y + along * shift.y;
    Point centre;
    corners.clear();
    for (const Cell& f : final_cells) {
      const Square q{f.x + ox, f.y + oy, f.x + ox + 1, f.y + oy + 1};
      centre.x += (q.x0 + 0.5) / n;
      centre.y += (q.y0 + 0.5) / n;
      const int level = f.z - supports.table_z;
      if (level < 0 || level >= static_cast<int>(supports.tops.size())) continue;
      for (const Square& t : supports.tops[level]) {
        const double x0 = std::max(q.x0, t.x0), x1 = std::min(q.x1, t.x1);
        const double y0 = std::max(q.y0, t.y0), y1 = std::min(q.y1, t.y1);
        if (x1 - x0 <= kEps || y1 - y0 <= kEps) continue;  // an edge holds nothing up
        for (double x : {x0, x1})
          for (double y : {y0, y1}) corners.push_back({x, y});
      }
    }
    // Nothing under it: the part falls a cubit or more (beyond the drop allowance) and lands a
    // layer too low for the push. Too little or too one-sided: it topples.
    if (!strictly_inside_hull(corners, centre)) return false;
  }
  return true;
}

Supports supports_without(const Shape& target, const Solution& s, const Pads& pads,
                          double pad_cubits, int pushed) {
  const Box box = bounding_box(target.cells);
  Supports out;
  out.table_z = box.min.z;
  out.tops.resize(box.max.z - box.min.z + 1);
  // The table: wider than anything that can stand on it.
  out.tops[0].push_back({box.min.x - 4.0, box.min.y - 4.0, box.max.x + 5.0, box.max.y + 5.0});
  for (size_t q = 0; q < s.parts.size(); ++q) {
    if (static_cast<int>(q) == pushed) continue;
    const double dx = pads.x[q] * pad_cubits, dy = pads.y[q] * pad_cubits;
    for (const Cell& c : s.parts[q].cells) {
      const int level = c.z + 1 - out.table_z;
      if (level >= static_cast<int>(out.tops.size())) continue;  // nothing stands above the top
      out.tops[level].push_back({c.x + dx, c.y + dy, c.x + dx + 1, c.y + dy + 1});
    }
  }
  return out;
}

int drop_unsettled_pushes(const Shape& target, const Solution& s, const Pads& pads,
                          double pad_cubits, SolutionModel* m) {
  if (pads.cycle) return 0;  // not assemblable anyway
  int dropped = 0;
  for (int p = 0; p < m->n; ++p) {
    PartEntry& e = m->parts[p];
    const PartMask others = m->all & ~(PartMask{1} << p);
    bool judged = false;
    Supports supports;
    int settles[2][2] = {{-1, -1}, {-1, -1}};  // by finger axis and push sign: 0 no, 1 yes
    std::vector<PutOption> kept;
    for (const PutOption& o : e.push) {
      if ((o.fingers | o.gripper) & others) {  // never usable: leave it
        kept.push_back(o);
        continue;
      }
      if (!judged) {
        supports = supports_without(target, s, pads, pad_cubits, p);
        judged = true;
      }
      const bool along_x = o.grasp.axis == FingerAxis::x;
      int& verdict = settles[along_x ? 0 : 1][o.push > 0 ? 1 : 0];
      if (verdict < 0) {
        const Cell shift = along_x ? Cell{o.push, 0, 0} : Cell{0, o.push, 0};
        verdict = push_settles(s.parts[p].cells, shift, pads.x[p] * pad_cubits,
                               pads.y[p] * pad_cubits, supports);
      }
      if (verdict)
        kept.push_back(o);
      else
        ++dropped;
    }
    if (judged) e.push.swap(kept);
  }
  return dropped;
}

}  // namespace somaplan::detail
