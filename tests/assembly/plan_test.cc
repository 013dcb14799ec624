// plan_assembly end to end: every plan goes through check_plan (the referee, which shares no
// search code with the planner), the ranking, boredom, cancellation, errors.
#include <gtest/gtest.h>

#include <thread>

#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/library.h"

namespace somaplan {
namespace {

Shape figure(const char* name) {
  const Figure* f = find_figure(name);
  EXPECT_NE(f, nullptr) << name;
  return f->shape;
}

void expect_checked(const Plan& p) {
  auto v = check_plan(p);
  EXPECT_FALSE(v.has_value()) << to_string(*v);
  int manipulations = 0, pushes = 0;
  for (const Step& s : p.steps) {
    manipulations += static_cast<int>(s.manipulations.size());
    pushes += s.push.has_value();
  }
  EXPECT_EQ(manipulations, p.stats.manipulations);
  EXPECT_EQ(pushes, p.stats.pushes);
}

TEST(Plan, CubeBestPlanIsCheckedAndMinimal) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.settled_push = o.padded_clearance = o.stable_pad_closing = false;  // RULES.md alone (8)
  PlanResult r =
      plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, nullptr);
  ASSERT_EQ(r.status, PlanStatus::succeeded);
  ASSERT_EQ(r.plans.size(), 1u);
  expect_checked(r.plans[0]);
  EXPECT_EQ(r.plans_rejected, 0u);
  // No cube solution is assemblable without regrasp or without the push (RULES.md 8), so the
  // best conceivable plan has one manipulation and one push; the best found must be at least
  // that, and the census says plans with at most one manipulation per part exist.
  EXPECT_GE(r.plans[0].stats.manipulations, 1);
  EXPECT_EQ(r.plans[0].stats.pushes, 1);
  EXPECT_TRUE(r.plans[0].steps.back().push.has_value());
  // Failure-directed backtracking into the solver: orientations no regrasp reaches (4 of the
  // zed's) are never generated, and no assemblable solution is lost by it.
  EXPECT_GT(r.placements_removed, 0u);
  EXPECT_LT(r.solutions_examined, 11520u);
  EXPECT_EQ(r.failures[static_cast<int>(Failure::none)], 4704u);
  EXPECT_EQ(r.failures[static_cast<int>(Failure::regrasp_impossible)] +
                r.failures[static_cast<int>(Failure::finger_clearance)] +
                r.failures[static_cast<int>(Failure::gripper_clearance)] + 4704u,
            r.solutions_examined);
}

TEST(Plan, EveryAssemblableCubeSolutionYieldsACheckedPlanRankedInOrder) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.settled_push = o.padded_clearance = o.stable_pad_closing = false;  // RULES.md alone (8)
  o.best_k = 5000;
  PlanResult r =
      plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, nullptr);
  EXPECT_EQ(r.plans.size(), 4704u);
  EXPECT_EQ(r.plans_rejected, 0u) << r.last_rejection;
  for (size_t i = 0; i < r.plans.size(); ++i) {
    expect_checked(r.plans[i]);
    if (i == 0) continue;
    const PlanStats &a = r.plans[i - 1].stats, &b = r.plans[i].stats;
    EXPECT_LE(std::tuple(a.manipulations, a.pushes), std::tuple(b.manipulations, b.pushes));
  }
}

TEST(Plan, FirstFoundStopsEarlyWithACheckedPlan) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.first_found = true;
  PlanControl control;
  PlanResult r =
      plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, &control);
  ASSERT_EQ(r.status, PlanStatus::succeeded);
  expect_checked(r.plans.at(0));
  EXPECT_LT(r.solutions_examined, 100u);
  EXPECT_EQ(control.plans_found.load(), 1u);
  EXPECT_EQ(control.stage.load(), 4);
}

TEST(Plan, OtherFiguresPlanAndCheck) {
  PartSet parts = soma_parts();
  for (const char* name : {"tower", "skyscraper", "steps"}) {
    PlanOptions o;
    o.first_found = true;
    PlanResult r =
        plan_assembly(figure(name), parts, default_layout(parts), RobotSettings{}, o, nullptr);
    ASSERT_EQ(r.status, PlanStatus::succeeded) << name;
    expect_checked(r.plans.at(0));
  }
}

TEST(Plan, NoPlanIsProvedWhenNoneExists) {
  // The pyramid: every solution is put-graspable, none can be regrasped within two.
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  PlanResult r =
      plan_assembly(figure("pyramid"), parts, default_layout(parts), RobotSettings{}, o, nullptr);
  EXPECT_EQ(r.status, PlanStatus::no_plan);
  EXPECT_TRUE(r.plans.empty());
}

TEST(Plan, ASolutionLimitIsNoProof) {
  // Stopped by max_solutions before every solution was examined, the search has proved
  // nothing: the status is bored, never no_plan (RULES.md 8).
  // Without the last-part push no cube solution is assemblable, yet every one is examined.
  PartSet parts = soma_parts();
  RobotSettings no_push;
  no_push.allow_last_push = false;
  PlanOptions o;
  o.boredom = false;
  o.max_solutions = 1;
  PlanResult r = plan_assembly(figure("cube"), parts, default_layout(parts), no_push, o, nullptr);
  EXPECT_EQ(r.status, PlanStatus::bored);
  EXPECT_EQ(r.solutions_examined, 1u);
  o.max_solutions = 0;
  PlanResult all = plan_assembly(figure("cube"), parts, default_layout(parts), no_push, o, nullptr);
  EXPECT_EQ(all.status, PlanStatus::no_plan);
  EXPECT_GT(all.solutions_examined, 1u);
}

TEST(Plan, CancelReachesTheSolverBetweenSolutions) {
  // Bedlam's solutions are far apart in the search: a cancel raised while the solver is between
  // two of them must still stop the job (the solver polls PlanControl through should_stop).
  const PartSet& parts = find_puzzle("bedlam")->parts;
  PlanControl control;
  std::thread canceller([&] {
    while (control.solutions_examined.load() == 0) std::this_thread::yield();
    control.cancel = true;
  });
  PlanOptions o;
  o.boredom = false;
  PlanResult r =
      plan_assembly(figure("bedlam"), parts, default_layout(parts), RobotSettings{}, o, &control);
  canceller.join();
  EXPECT_EQ(r.status, PlanStatus::cancelled);
  EXPECT_GE(r.solutions_examined, 1u);
}

TEST(Plan, BoredomGivesSolutionsUp) {
  PartSet parts = soma_parts();
  RobotSettings impatient;
  impatient.solution_budget_s = 0;
  PlanOptions o;
  o.max_solutions = 200;
  PlanResult r = plan_assembly(figure("cube"), parts, default_layout(parts), impatient, o, nullptr);
  EXPECT_EQ(r.status, PlanStatus::bored);
  EXPECT_GT(r.solutions_bored, 0u);
  EXPECT_EQ(r.failures[static_cast<int>(Failure::bored)], r.solutions_bored);
  // Without boredom the same budget is ignored: the search is complete.
  o.boredom = false;
  PlanResult c = plan_assembly(figure("cube"), parts, default_layout(parts), impatient, o, nullptr);
  EXPECT_EQ(c.status, PlanStatus::succeeded);
  EXPECT_EQ(c.solutions_bored, 0u);
}

TEST(Plan, CancelStopsTheSearch) {
  PartSet parts = soma_parts();
  PlanControl control;
  control.cancel = true;
  PlanResult r = plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{},
                               PlanOptions{}, &control);
  EXPECT_EQ(r.status, PlanStatus::cancelled);
  EXPECT_EQ(r.solutions_examined, 0u);
  Census c = census(figure("cube"), parts, default_layout(parts), RobotSettings{}, &control);
  EXPECT_TRUE(c.cancelled);
  EXPECT_EQ(c.fixed_solutions, 0u);
}

TEST(Plan, RobotSettingsChangeTheFigures) {
  PartSet parts = soma_parts();
  RobotSettings one;
  one.max_manipulations = 1;
  Census c1 = census(figure("cube"), parts, default_layout(parts), one, nullptr);
  ASSERT_EQ(c1.assemblable.size(), 2u);
  EXPECT_EQ(c1.assemblable[1], 4064u);
  RobotSettings no_push;
  no_push.allow_last_push = false;
  Census c2 = census(figure("cube"), parts, default_layout(parts), no_push, nullptr);
  EXPECT_EQ(c2.put_graspable_with_push, 0u);
  EXPECT_EQ(c2.assemblable.back(), 0u);
}

TEST(Plan, WithoutThePushTheCubeHasNoPlan) {
  PartSet parts = soma_parts();
  RobotSettings no_push;
  no_push.allow_last_push = false;
  PlanOptions o;
  o.boredom = false;
  PlanResult r = plan_assembly(figure("cube"), parts, default_layout(parts), no_push, o, nullptr);
  EXPECT_EQ(r.status, PlanStatus::no_plan);
  EXPECT_EQ(r.failures[static_cast<int>(Failure::none)], 0u);
}

TEST(Plan, BadInputIsAnInputError) {
  PartSet parts = soma_parts();
  Layout layout = default_layout(parts);
  layout.pop_back();
  EXPECT_THROW(
      plan_assembly(figure("cube"), parts, layout, RobotSettings{}, PlanOptions{}, nullptr),
      InputError);
  Shape small{"small", {{0, 0, 0}, {1, 0, 0}}};
  EXPECT_THROW(census(small, parts, default_layout(parts), RobotSettings{}, nullptr), InputError);
}

TEST(Plan, OtherPartSetsUseTheirDefaultLayout) {
  const Puzzle* d = find_puzzle("diabolical");
  ASSERT_NE(d, nullptr);
  Census c =
      census(figure("diabolical"), d->parts, default_layout(d->parts), RobotSettings{}, nullptr);
  EXPECT_EQ(c.fixed_solutions, 624u);  // the solver's figure for this shape
  EXPECT_GT(c.pad_cycle, 0u);          // interlocked parts exist in this puzzle
  uint64_t total = 0;
  for (uint64_t f : c.failures) total += f;
  EXPECT_EQ(total, c.fixed_solutions);
}

}  // namespace
}  // namespace somaplan
