// The planner's stages on their own: regrasp tables, pads, the ordering searches.
#include <gtest/gtest.h>

#include <algorithm>

#include "assemble/ordering.h"
#include "assemble/pads.h"
#include "assemble/regrasp.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {
namespace {

TEST(Regrasp, HeldPoseIgnoresTurnsAboutTheVertical) {
  Cells ell{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}};
  Cells turned = rotate(ell, axis_turn(2, 1));  // finger axis x becomes y
  Cell g = axis_turn(2, 1).apply(Cell{0, 0, 1});
  EXPECT_EQ(held_pose(ell, {0, 0, 1}, 0), held_pose(turned, g, 1));
  EXPECT_EQ(held_pose(ell, {0, 0, 1}, 0), held_pose(rotate(ell, axis_turn(2, 2)), {0, 0, 1}, 0));
  EXPECT_NE(held_pose(ell, {0, 0, 1}, 0), held_pose(ell, {0, 0, 1}, 1));
}

TEST(Regrasp, PresentedOrientationNeedsNoRegrasp) {
  PartSet parts = soma_parts();
  Layout layout = default_layout(parts);
  for (size_t i = 0; i < parts.size(); ++i) {
    PartRegrasp r = build_regrasp(parts[i], layout[i], RobotSettings{});
    EXPECT_EQ(r.acquisition, parts[i].name == "zed" ? Acquisition::pick : Acquisition::get);
    // The presented pose, turned about the vertical, is put down with no regrasp (RULES.md 5).
    int cost = -1;
    Cells p = normalize(layout[i].cells);
    for (size_t o = 0; o < r.orientations.size(); ++o) {
      if (r.orientations[o].cells != normalize(rotate(p, axis_turn(2, 1)))) continue;
      for (const OrientedGrasp& g : r.grasps[o])
        if (g.cost >= 0 && (cost < 0 || g.cost < cost)) cost = g.cost;
    }
    EXPECT_EQ(cost, 0) << parts[i].name;
    // Every level up to the limit is populated, and nothing beyond it.
    int max_level = 0;
    for (const HeldNode& n : r.nodes) max_level = std::max(max_level, n.level);
    // Only the ell has held poses first reached with a second manipulation (4 orientations
    // need it; RULES.md 8's figures for 1 and 2 manipulations differ because of them).
    EXPECT_EQ(max_level, parts[i].name == "ell" ? 2 : 1) << parts[i].name;
    // The zed (picked on its long edge) cannot be brought into 4 of its 12 orientations.
    int unreachable = static_cast<int>(std::count(r.reachable.begin(), r.reachable.end(), false));
    EXPECT_EQ(unreachable, parts[i].name == "zed" ? 4 : 0) << parts[i].name;
  }
}

TEST(Regrasp, NoTiltAndNoManipulationShrinkTheReach) {
  PartSet parts = soma_parts();
  Layout layout = default_layout(parts);
  RobotSettings none;
  none.max_manipulations = 0;
  RobotSettings flat;
  flat.allow_tilt = false;
  for (size_t i = 0; i < parts.size(); ++i) {
    PartRegrasp full = build_regrasp(parts[i], layout[i], RobotSettings{});
    PartRegrasp r0 = build_regrasp(parts[i], layout[i], none);
    PartRegrasp rt = build_regrasp(parts[i], layout[i], flat);
    EXPECT_LT(r0.nodes.size(), full.nodes.size());
    EXPECT_LE(rt.nodes.size(), full.nodes.size());
    for (const HeldNode& n : r0.nodes) EXPECT_EQ(n.level, 0);
    for (const HeldNode& n : rt.nodes)
      for (const Manipulation& m :
           manipulations_to(rt, static_cast<int>(&n - rt.nodes.data()), nullptr)) {
        EXPECT_EQ(m.put_tilt, 0);
        EXPECT_EQ(m.get_tilt, 0);
      }
  }
}

TEST(Pads, ChainAndCycle) {
  // Three cubies in a row along x: offsets 0, 1, 2; along y all 0.
  Pads chain = pad_offsets({{{0, 0, 0}}, {{1, 0, 0}}, {{2, 0, 0}}});
  ASSERT_FALSE(chain.cycle);
  EXPECT_EQ(chain.x, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(chain.y, (std::vector<int>{0, 0, 0}));
  // A branch: the longest chain wins (part 3 touches 1 (offset 1) and 0 (offset 0)).
  Pads branch =
      pad_offsets({{{0, 0, 0}}, {{1, 0, 0}}, {{0, 1, 0}, {1, 1, 0}}, {{2, 0, 0}, {2, 1, 0}}});
  ASSERT_FALSE(branch.cycle);
  EXPECT_EQ(branch.x, (std::vector<int>{0, 1, 0, 2}));
  EXPECT_EQ(branch.y, (std::vector<int>{0, 0, 1, 0}));
  // Two U shapes hooked into each other along x: interlocked, not spaceable.
  Cells a{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}};
  Cells b{{1, 0, 0}, {1, -1, 0}, {2, -1, 0}, {3, -1, 0}, {3, 0, 0}};
  EXPECT_TRUE(pad_offsets({a, b}).cycle);
}

// On every cube solution, the depth-first search with memo and backjumping finds an order
// exactly when the dynamic program does, and never a cheaper one than the best.
TEST(Ordering, FirstAndBestAgreeOnEveryCubeSolution) {
  PartSet parts = soma_parts();
  Layout layout = default_layout(parts);
  std::vector<PartRegrasp> rg;
  for (size_t i = 0; i < parts.size(); ++i)
    rg.push_back(build_regrasp(parts[i], layout[i], RobotSettings{}));
  Shape cube = find_figure("cube")->shape;
  SolverOptions so;
  so.threads = 1;
  uint64_t both = 0, n = 0;
  OrderStats dfs, dp, lazy, plain;
  solve(cube, parts, SolveMode::all, so, nullptr, [&](const Solution& s) {
    SolutionModel m = build_model(cube, parts, s, rg);
    Order a, b, c;
    bool fa = first_order(m, 2, true, 0, &a, &dfs);
    bool fc = first_order(m, 2, true, 0, &c, &lazy, SearchOptions{DeadParts::at_dead_end, true});
    EXPECT_EQ(fa, fc);
    Order d;
    EXPECT_EQ(fa, first_order(m, 2, true, 0, &d, &plain, SearchOptions{DeadParts::off, false}));
    bool fb = best_order(m, 2, true, 0, &b, &dp);
    Verdict v = verdict(m, 2, true, &dp);
    EXPECT_EQ(fa, fb);
    EXPECT_EQ(fb, v.with_push > kGraspable);
    if (fa && fb) {
      ++both;
      EXPECT_GE(a.manipulations * 2 + a.pushes, b.manipulations * 2 + b.pushes);
      EXPECT_EQ(a.entries.size(), parts.size());
    }
    ++n;
    return true;
  });
  EXPECT_EQ(n, 11520u);
  EXPECT_EQ(both, 4704u);
  // The prunings are at work (each counted where it acts).
  EXPECT_GT(dfs.dead_part_prunes, 0u);
  EXPECT_EQ(dfs.backjumps, 0u);  // eager: the culprit is always the part just placed
  EXPECT_GT(lazy.backjumps, 0u);
  EXPECT_GT(lazy.levels_skipped, lazy.backjumps);
  EXPECT_GT(dfs.memo_hits, 0u);
  EXPECT_GT(dp.memo_hits, 0u);
  // What the memo and the dead-part rule save over the plain search over orders.
  EXPECT_GT(plain.states, lazy.states);
  EXPECT_GT(lazy.states, dfs.states);
}

}  // namespace
}  // namespace somaplan::detail

namespace somaplan {
namespace {

TEST(AssignPads, RecomputesFromFinalCellsAndRefusesCycles) {
  Plan plan;
  for (const Cells& c : {Cells{{0, 0, 0}}, Cells{{1, 0, 0}}, Cells{{1, 1, 0}}}) {
    Step s;
    s.final_cells = c;
    s.pad_x = s.pad_y = 7;
    plan.steps.push_back(s);
  }
  ASSERT_TRUE(assign_pads(plan));
  EXPECT_EQ(plan.steps[1].pad_x, 1);
  EXPECT_EQ(plan.steps[2].pad_x, 0);
  EXPECT_EQ(plan.steps[2].pad_y, 1);
  Plan hooked;
  for (const Cells& c : {Cells{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}},
                         Cells{{1, 0, 0}, {1, -1, 0}, {2, -1, 0}, {3, -1, 0}, {3, 0, 0}}}) {
    Step s;
    s.final_cells = c;
    s.pad_x = 5;
    hooked.steps.push_back(s);
  }
  EXPECT_FALSE(assign_pads(hooked));
  EXPECT_EQ(hooked.steps[0].pad_x, 5);  // untouched
}

}  // namespace
}  // namespace somaplan
