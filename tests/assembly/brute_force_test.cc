// A brute-force cross-check of the ordering search: every one of the n! orders and, for each
// part, every put grasp, written straight from RULES.md 4 on cell lists with no masks, no memo
// and no pruning. Only the regrasp cost of a held pose comes from the planner (regrasp.h; its
// tables are tested on their own in stages_test.cc and by check_plan on every plan).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "assemble/ordering.h"
#include "assemble/regrasp.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {
namespace {

bool has(const Cells& cells, Cell c) {
  return std::find(cells.begin(), cells.end(), c) != cells.end();
}

int top(const Cells& cells) {
  int z = cells[0].z;
  for (Cell c : cells) z = std::max(z, c.z);
  return z;
}

// Cheapest regrasp cost of any grasp valid for part cells p entering assemblage a, or -1 when no
// grasp is valid at all (-2: valid grasps exist but none is reachable within max_m).
// push: the last part's displaced put-down instead of the straight one.
int cheapest_grasp(const Cells& p, const Cells& a, const PartRegrasp& r, int max_m, bool push) {
  const Cell axes[2] = {{1, 0, 0}, {0, 1, 0}};
  int best = -1;
  int a_top = a.empty() ? -1000 : top(a);
  for (Cell g : p) {
    if (g.z != top(p)) continue;  // 3.2: top layer of the part
    for (int ax = 0; ax < 2; ++ax) {
      Cell d = axes[ax];
      if (has(p, g + d) || has(p, g - d)) continue;  // 3.1: own cells
      if (g.z < a_top) continue;                     // 4.4 gripper clearance
      bool ok = false;
      if (!push) {
        ok = !has(a, g + d) && !has(a, g - d);  // 4.3 fingers
      } else {
        for (int s : {1, -1}) {
          Cell shift{d.x * s, d.y * s, 0};
          bool free = true;
          for (Cell c : p) {
            Cell x = c + shift;
            if (has(a, x)) free = false;  // displaced cells free of A
            for (Cell u : a)
              if (u.x == x.x && u.y == x.y && u.z > x.z) free = false;  // path above them
          }
          Cell gd = g + shift;
          if (has(a, gd + d) || has(a, gd - d)) free = false;  // fingers at the displaced pose
          ok |= free;
        }
      }
      if (!ok) continue;
      auto it = r.index.find(held_pose(p, g, ax));
      int cost = it == r.index.end() ? 99 : r.nodes[it->second].level;
      if (cost > max_m) cost = 99;
      if (best < 0 || cost < best) best = cost;
    }
  }
  return best == 99 ? -2 : best;
}

struct Brute {
  bool graspable_no_push = false, graspable_with_push = false;
  int min_per_part = 99;  // over orders: the largest per-part cost, minimised
  int best_total = -1;    // fewest manipulations (per part <= max_m), then pushes
  int best_pushes = -1;
};

Brute brute_force(const Solution& s, const std::vector<PartRegrasp>& rg, int max_m) {
  const int n = static_cast<int>(s.parts.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Brute b;
  do {
    Cells a;
    bool ghostly = true;  // 4.1 and 4.2 for every part
    int worst = 0, total = 0, pushes = 0, worst_no_push = 0;
    for (int k = 0; k < n && ghostly; ++k) {
      const Cells& p = s.parts[order[k]].cells;
      for (Cell c : p) {
        for (Cell u : a)
          if (u.x == c.x && u.y == c.y && u.z > c.z) ghostly = false;  // 4.1 path
        Cell below = c - Cell{0, 0, 1};
        if (c.z > 0 && !has(p, below) && !has(a, below)) ghostly = false;  // 4.2 support
      }
      if (!ghostly) break;
      const PartRegrasp& r = rg[s.parts[order[k]].part];
      int straight = cheapest_grasp(p, a, r, max_m, false);
      int cost = straight;
      bool pushed = false;
      if (k == n - 1) {
        int pushc = cheapest_grasp(p, a, r, max_m, true);
        auto rank = [](int c) { return c == -1 ? 1000 : c == -2 ? 500 : c; };
        if (rank(pushc) < rank(straight)) {
          cost = pushc;
          pushed = true;
        }
      }
      if (straight == -1) worst_no_push = 1000;
      if (cost == -1)
        worst = 1000;  // no valid grasp at all
      else
        worst = std::max(worst, cost == -2 ? 99 : cost);
      total += cost < 0 ? 1000 : cost;
      pushes += pushed;
      a.insert(a.end(), p.begin(), p.end());
    }
    if (!ghostly) continue;
    if (worst_no_push < 1000) b.graspable_no_push = true;
    if (worst < 1000) b.graspable_with_push = true;
    b.min_per_part = std::min(b.min_per_part, worst);
    if (worst <= max_m && (b.best_total < 0 || total < b.best_total ||
                           (total == b.best_total && pushes < b.best_pushes))) {
      b.best_total = total;
      b.best_pushes = pushes;
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return b;
}

struct Sampled {
  uint64_t sampled = 0, assemblable = 0;
};

// Every stride-th solution of the figure: the brute force and the planner's searches agree.
Sampled cross_check(const char* figure_name, uint64_t stride) {
  const Figure* f = find_figure(figure_name);
  const PartSet& parts = find_puzzle(f->puzzle)->parts;
  Layout layout = default_layout(parts);
  RobotSettings robot;
  std::vector<PartRegrasp> rg;
  for (size_t i = 0; i < parts.size(); ++i) rg.push_back(build_regrasp(parts[i], layout[i], robot));
  const Shape& cube = f->shape;
  SolverOptions so;
  so.threads = 1;
  uint64_t index = 0;
  Sampled out;
  solve(cube, parts, SolveMode::all, so, nullptr, [&](const Solution& s) {
    if (index++ % stride != 0) return true;
    ++out.sampled;
    Brute b = brute_force(s, rg, robot.max_manipulations);
    OrderStats st;
    SolutionModel m = build_model(cube, parts, s, rg);
    Verdict v = verdict(m, robot.max_manipulations, true, &st);
    EXPECT_EQ(b.graspable_no_push, v.no_push >= kGraspable) << "solution " << index - 1;
    EXPECT_EQ(b.graspable_with_push, v.with_push >= kGraspable) << "solution " << index - 1;
    for (int k = 0; k <= robot.max_manipulations; ++k)
      EXPECT_EQ(b.min_per_part <= k, v.with_push >= kGraspable + 1 + robot.max_manipulations - k)
          << "solution " << index - 1 << " k " << k;
    Order o;
    bool found = best_order(m, robot.max_manipulations, true, 0, &o, &st);
    EXPECT_EQ(found, b.best_total >= 0) << "solution " << index - 1;
    if (found && b.best_total >= 0) {
      ++out.assemblable;
      EXPECT_EQ(o.manipulations, b.best_total) << "solution " << index - 1;
      EXPECT_EQ(o.pushes, b.best_pushes) << "solution " << index - 1;
    }
    return true;
  });
  return out;
}

TEST(BruteForce, AgreesWithTheOrderingSearchOnSampledCubeSolutions) {
  Sampled s = cross_check("cube", 149);  // 78 solutions spread over the whole enumeration
  EXPECT_EQ(s.sampled, 78u);
  EXPECT_GT(s.assemblable, 10u);  // the sample exercises both verdicts
  EXPECT_LT(s.assemblable, s.sampled);
}

// Shapes that are not a box: overhangs, towers, parts standing proud (gripper clearance).
TEST(BruteForce, AgreesOnOtherFigures) {
  Sampled tower = cross_check("tower", 31);
  EXPECT_EQ(tower.sampled, 50u);
  EXPECT_GT(tower.assemblable, 0u);
  Sampled steps = cross_check("steps", 1);
  EXPECT_GT(steps.sampled, 0u);
  Sampled diabolical = cross_check("diabolical", 13);
  EXPECT_EQ(diabolical.sampled, 48u);
}

}  // namespace
}  // namespace somaplan::detail
