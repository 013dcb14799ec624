// Every shipped figure that has a plan, best three plans each, under the default robot and two
// others, executed as motion (labelled slow; SOMAPLAN_SLOW_TESTS=1 as CI sets it).
//
// A plan either builds its figure, or stops with a fault that one of the two open findings of
// issue 11 explains, each recognised here from the plan itself, independently of the simulator:
// - the last part's displaced pose is not stable (RULES.md 4 reads "support is not required at
//   the displaced pose"; released there, the part falls or topples before it can be pushed);
// - two parts diagonal to each other in a layer collide: the pads (RULES.md 7) separate faces
//   that mate along an axis, not parts that meet at an edge once both are padded.
// Any other fault fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <set>

#include "sim_support.h"

namespace somaplan {
namespace {

using testing::simulate;

bool contains(const Cells& cells, Cell c) {
  return std::find(cells.begin(), cells.end(), c) != cells.end();
}

// RULES.md 6 applied to the last part at its displaced pose, on the table and the assemblage.
bool displaced_pose_unstable(const Plan& plan) {
  const Step& last = plan.steps.back();
  if (!last.push) return false;
  const Cells& d = last.push->displaced;
  Cells a;
  for (size_t i = 0; i + 1 < plan.steps.size(); ++i)
    a.insert(a.end(), plan.steps[i].final_cells.begin(), plan.steps[i].final_cells.end());
  std::vector<std::pair<double, double>> corners;
  double cx = 0, cy = 0;
  for (const Cell& c : d) {
    cx += c.x / static_cast<double>(d.size());
    cy += c.y / static_cast<double>(d.size());
    if (c.z == 0 || contains(a, {c.x, c.y, c.z - 1}))
      for (double dx : {-0.5, 0.5})
        for (double dy : {-0.5, 0.5}) corners.emplace_back(c.x + dx, c.y + dy);
  }
  if (corners.empty()) return true;
  // Strictly inside the hull of the resting squares: inside every supporting half-plane.
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  auto cross = [](auto o, auto p, auto q) {
    return (p.first - o.first) * (q.second - o.second) -
           (p.second - o.second) * (q.first - o.first);
  };
  std::vector<std::pair<double, double>> h;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = h.size();
    for (const auto& p : corners) {
      while (h.size() >= base + 2 && cross(h[h.size() - 2], h.back(), p) <= 0) h.pop_back();
      h.push_back(p);
    }
    h.pop_back();
    std::reverse(corners.begin(), corners.end());
  }
  if (h.size() < 3) return true;
  for (size_t i = 0; i < h.size(); ++i)
    if (cross(h[i], h[(i + 1) % h.size()], std::pair{cx, cy}) <= 1e-9) return true;
  return false;
}

// Two parts the fault names whose final cells meet diagonally in a layer.
bool diagonal_parts_named(const Plan& plan, const std::string& fault) {
  std::vector<const Step*> named;
  for (const Step& s : plan.steps)
    for (size_t at = fault.find(" " + s.part); at != std::string::npos;
         at = fault.find(" " + s.part, at + 1)) {
      const size_t end = at + 1 + s.part.size();
      if (end == fault.size() || !std::isalnum(static_cast<unsigned char>(fault[end]))) {
        named.push_back(&s);
        break;
      }
    }
  for (const Step* p : named)
    for (const Step* q : named)
      if (p != q)
        for (const Cell& c : p->final_cells)
          for (const Cell& e : q->final_cells)
            if (c.z == e.z && std::abs(c.x - e.x) == 1 && std::abs(c.y - e.y) == 1) return true;
  return false;
}

TEST(SimAllFigures, EveryPlannedFigureExecutesOrStopsWithAnOpenFinding) {
  if (std::getenv("SOMAPLAN_SLOW_TESTS") == nullptr) GTEST_SKIP() << "set SOMAPLAN_SLOW_TESTS=1";
  int built = 0, unstable = 0, diagonal = 0, figures_planned = 0;
  for (const auto& [robot_name, base] : testing::sim_robots()) {
    RobotSettings robot = base;
    robot.solution_budget_s = 2;
    robot.job_deadline_s = 10;
    for (const Figure& f : somaplan::figures()) {
      const std::vector<Plan> plans = testing::sim_plans(f.name, 3, robot);
      if (plans.empty()) continue;
      ++figures_planned;
      for (size_t i = 0; i < plans.size(); ++i) {
        const std::string what = f.name + " plan " + std::to_string(i) + ", " + robot_name;
        const sim::RunResult r = simulate(plans[i]);
        if (r.ok) {
          EXPECT_EQ(r.built, sorted(plans[i].target.cells)) << what;
          ++built;
        } else if (displaced_pose_unstable(plans[i]) &&
                   r.fault.find("released " + plans[i].steps.back().part) != std::string::npos) {
          ++unstable;
        } else if (diagonal_parts_named(plans[i], r.fault)) {
          ++diagonal;
        } else {
          ADD_FAILURE() << what << ": " << r.fault;
        }
      }
    }
  }
  std::printf("built %d, displaced pose unstable %d, diagonal neighbours %d (%d figure runs)\n",
              built, unstable, diagonal, figures_planned);
  EXPECT_GT(built, 3 * (unstable + diagonal));
}

}  // namespace
}  // namespace somaplan
