// The last part's push must settle (planner/src/assemble/displaced_pose.h): released at the
// displaced pose, the part rests there, stable, all the way in. A reading stricter than RULES.md 4,
// which does not require support there; the checker (RULES.md alone) still passes every plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "assemble/displaced_pose.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/input/library.h"

namespace somaplan {
namespace {

using detail::push_settles;
using detail::Supports;

// The table at z = 0 and the tops of an assemblage's cubies, each moved by (dx, dy) cubits.
Supports resting_on(const Cells& assemblage, double dx = 0, double dy = 0) {
  Supports s;
  s.tops.resize(4);
  s.tops[0].push_back({-10, -10, 10, 10});
  for (const Cell& c : assemblage)
    s.tops[c.z + 1].push_back({c.x + dx, c.y + dy, c.x + dx + 1, c.y + dy + 1});
  return s;
}

TEST(DisplacedPose, APartOverTheAssemblageSettles) {
  // A bar of two on a floor of three: displaced by +x it still lies on the floor.
  const Cells bar{{0, 0, 1}, {1, 0, 1}};
  EXPECT_TRUE(push_settles(bar, {1, 0, 0}, 0, 0, resting_on({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}})));
}

TEST(DisplacedPose, APartHalfOverNothingTopples) {
  // The same bar on a floor of two: displaced by +x, its centre is over the floor's edge.
  const Cells floor{{0, 0, 0}, {1, 0, 0}};
  const Cells bar{{0, 0, 1}, {1, 0, 1}};
  EXPECT_FALSE(push_settles(bar, {1, 0, 0}, 0, 0, resting_on(floor)));
  // Displaced by -x the same: one cubie over nothing, the centre on the edge.
  EXPECT_FALSE(push_settles(bar, {-1, 0, 0}, 0, 0, resting_on(floor)));
  // Three long, displaced by one, two of three rest: stable.
  const Cells long_bar{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}};
  EXPECT_TRUE(
      push_settles(long_bar, {1, 0, 0}, 0, 0, resting_on({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}})));
}

TEST(DisplacedPose, APartOverNothingFalls) {
  // Displaced sideways off a single-column support: nothing is under it at all.
  EXPECT_FALSE(push_settles({{0, 0, 1}}, {0, 1, 0}, 0, 0, resting_on({{0, 0, 0}})));
  // On the table nothing can fall.
  EXPECT_TRUE(push_settles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, -1, 0}, 0, 0, resting_on({})));
}

TEST(DisplacedPose, ThePadsMoveWhatItRestsOn) {
  // Bedlam's S (issue 11): five cubies, displaced -y, resting on two cubies of the layer below
  // whose squares span y 0..2; the centre is at y 0.1, inside by a tenth of a cubit on whole
  // cells. The supporting parts stand a pad (1/8 cubit) further along +y: it topples.
  const Cells s_final{{2, 0, 2}, {2, 0, 3}, {3, 0, 3}, {3, 1, 3}, {3, 2, 3}};
  const Cells under{{3, 0, 2}, {3, 1, 2}};
  EXPECT_TRUE(push_settles(s_final, {0, -1, 0}, 0, 0, resting_on(under)));
  EXPECT_FALSE(push_settles(s_final, {0, -1, 0}, 0, 0, resting_on(under, 0, 0.125)));
  // Its own pad along +y brings it back over them.
  EXPECT_TRUE(push_settles(s_final, {0, -1, 0}, 0, 0.125, resting_on(under, 0, 0.125)));
}

// RULES.md 6 on the supported squares, with doubles and no shared code: an independent judge of a
// plan's displaced pose (t = 0 of the push), every part where it stands (its pads).
bool displaced_pose_stable(const Plan& plan) {
  const Step& last = plan.steps.back();
  if (!last.push) return true;
  const double pad = plan.robot.pad_cubits;
  const double px = last.pad_x * pad, py = last.pad_y * pad;
  const Cells& d = last.push->displaced;
  double cx = 0, cy = 0;
  std::vector<std::pair<double, double>> pts;  // corners of the contact rectangles
  auto clip = [&](double x0, double y0, double ex0, double ey0) {
    const double lx = std::max(x0, ex0), hx = std::min(x0, ex0) + 1;
    const double ly = std::max(y0, ey0), hy = std::min(y0, ey0) + 1;
    if (hx - lx <= 1e-9 || hy - ly <= 1e-9) return;
    for (double x : {lx, hx})
      for (double y : {ly, hy}) pts.emplace_back(x, y);
  };
  for (const Cell& c : d) {
    cx += (c.x + px + 0.5) / d.size();
    cy += (c.y + py + 0.5) / d.size();
    if (c.z == 0) clip(c.x + px, c.y + py, c.x + px, c.y + py);
    for (size_t i = 0; i + 1 < plan.steps.size(); ++i)
      for (const Cell& e : plan.steps[i].final_cells)
        if (e.z == c.z - 1)
          clip(c.x + px, c.y + py, e.x + plan.steps[i].pad_x * pad,
               e.y + plan.steps[i].pad_y * pad);
  }
  if (pts.size() < 3) return false;
  // Every line through two corners with all corners on one side must have the centre strictly
  // on that side (the hull, without building it).
  for (const auto& p : pts)
    for (const auto& q : pts) {
      if (std::hypot(q.first - p.first, q.second - p.second) < 1e-9) continue;
      auto side = [&](double x, double y) {
        return (q.first - p.first) * (y - p.second) - (q.second - p.second) * (x - p.first);
      };
      bool all_left = true;
      for (const auto& r : pts) all_left = all_left && side(r.first, r.second) >= -1e-9;
      if (all_left && side(cx, cy) <= 1e-9) return false;
    }
  return true;
}

TEST(DisplacedPose, EveryCubePlanPushesOnlyWhereThePartSettles) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.best_k = 5000;
  o.padded_clearance = o.stable_pad_closing = false;  // this reading alone
  const PlanResult strict = plan_assembly(find_figure("cube")->shape, parts, default_layout(parts),
                                          RobotSettings{}, o, nullptr);
  o.settled_push = false;
  const PlanResult rules = plan_assembly(find_figure("cube")->shape, parts, default_layout(parts),
                                         RobotSettings{}, o, nullptr);
  // RULES.md 8's figure: 4704 assemblable solutions by the rules alone.
  EXPECT_EQ(rules.plans.size(), 4704u);
  EXPECT_EQ(rules.unsettled_push, 0u);
  int rules_unstable = 0;
  for (const Plan& p : rules.plans) rules_unstable += !displaced_pose_stable(p);
  EXPECT_GT(rules_unstable, 0) << "the finding: some rules-only plans release the part unstably";
  // The stricter planner: every plan still passes the checker and settles at its displaced pose;
  // the solutions it loses are exactly those the rules allowed only with an unsettled push.
  ASSERT_FALSE(strict.plans.empty());
  for (const Plan& p : strict.plans) {
    EXPECT_FALSE(check_plan(p).has_value());
    EXPECT_TRUE(displaced_pose_stable(p)) << "solution " << p.stats.solution_index;
  }
  EXPECT_GT(strict.unsettled_push, 0u);
  EXPECT_EQ(strict.plans.size() + strict.unsettled_push, rules.plans.size());
  EXPECT_LE(static_cast<int>(strict.unsettled_push), rules_unstable);
}

TEST(DisplacedPose, CensusKeepsRulesFiguresAndAddsTheSettledOnes) {
  PartSet parts = soma_parts();
  const Shape cube = find_figure("cube")->shape;
  Census c = census(cube, parts, default_layout(parts), RobotSettings{}, nullptr);
  EXPECT_EQ(c.put_graspable_with_push, 6984u);  // RULES.md 8, unchanged
  ASSERT_EQ(c.assemblable_settled_push.size(), 3u);
  EXPECT_LT(c.put_graspable_settled_push, c.put_graspable_with_push);
  EXPECT_GT(c.put_graspable_settled_push, 0u);
  EXPECT_LE(c.assemblable_settled_push[2], c.assemblable[2]);
  // The planner, complete and strict, finds a plan for exactly the settled assemblable ones.
  PlanOptions o;
  o.boredom = false;
  o.best_k = 5000;
  o.padded_clearance = o.stable_pad_closing = false;  // the census judges the settled push alone
  const PlanResult strict =
      plan_assembly(cube, parts, default_layout(parts), RobotSettings{}, o, nullptr);
  EXPECT_EQ(strict.plans.size(), c.assemblable_settled_push[2]);
}

}  // namespace
}  // namespace somaplan
