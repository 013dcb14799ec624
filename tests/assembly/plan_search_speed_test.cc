// The plan search's shortcuts (issue 13) give what the plain stages give: verdict_with_push is
// verdict's with_push on every model the planner builds, and the early rejections are counted.
#include <gtest/gtest.h>

#include <vector>

#include "assemble/displaced_pose.h"
#include "assemble/ordering.h"
#include "assemble/padded_clearance.h"
#include "assemble/pads.h"
#include "assemble/regrasp.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {
namespace {

// verdict_with_push against verdict on one model, every limit, with and without the push.
void expect_same_verdicts(const SolutionModel& m, const std::string& what) {
  for (int max_m = 0; max_m <= 2; ++max_m)
    for (bool push : {true, false}) {
      OrderStats a, b;
      ASSERT_EQ(verdict_with_push(m, max_m, push, &a), verdict(m, max_m, push, &b).with_push)
          << what << " max_m " << max_m << " push " << push;
    }
}

// Every model the planner judges: as built (RULES.md alone), then with the padded-clearance
// conflicts, then without the unsettled pushes, for the first `limit` solutions (0: all).
uint64_t check_figure(const char* name, uint64_t limit) {
  const Figure& f = *find_figure(name);
  const PartSet& parts = find_puzzle(f.puzzle)->parts;
  const Layout layout = default_layout(parts);
  const RobotSettings robot;
  std::vector<PartRegrasp> rg;
  for (size_t i = 0; i < parts.size(); ++i) rg.push_back(build_regrasp(parts[i], layout[i], robot));
  SolverOptions so;
  so.threads = 1;
  uint64_t n = 0;
  solve(f.shape, parts, SolveMode::all, so, nullptr, [&](const Solution& s) {
    SolutionModel m = build_model(f.shape, parts, s, rg);
    const std::string what = std::string(name) + " solution " + std::to_string(n);
    expect_same_verdicts(m, what);
    const Pads pads = pad_offsets(m.touch_x, m.touch_y);
    if (add_padded_conflicts(s, pads, robot.pad_cubits, &m) > 0)
      expect_same_verdicts(m, what + " padded");
    if (drop_unsettled_pushes(f.shape, s, pads, robot.pad_cubits, &m) > 0)
      expect_same_verdicts(m, what + " settled");
    ++n;
    return !::testing::Test::HasFatalFailure() && (limit == 0 || n < limit);
  });
  return n;
}

TEST(PlanSearchSpeed, VerdictWithPushIsVerdictsWithPushOnEveryCubeSolution) {
  EXPECT_EQ(check_figure("cube", 0), 11520u);
}

TEST(PlanSearchSpeed, VerdictWithPushIsVerdictsWithPushOnBedlam) {
  EXPECT_EQ(check_figure("bedlam", 3000), 3000u);
}

// A last part whose only free put is a push no regrasp reaches (cost -1): its entry is
// kGraspable (4.1-4.4 hold, no reachable grasp), so the verdict is kGraspable, not lower. The
// dead-part rule of the kGraspable pass must not count that push out for its cost.
TEST(PlanSearchSpeed, AnUnreachablePushStillMakesTheLastPartGraspable) {
  SolutionModel m;
  m.n = 2;
  m.all = 3;
  m.parts.resize(2);
  PutOption free_put;
  free_put.cost = 0;
  m.parts[0].straight = {free_put};
  m.parts[1].support = 1;  // part 1 stands on part 0: part 0 goes in first
  PutOption blocked = free_put;
  blocked.fingers = 1;  // part 0 in a finger cell
  m.parts[1].straight = {blocked};
  PutOption push = free_put;
  push.push = 1;
  push.cost = -1;
  m.parts[1].push = {push};
  m.touch_x.assign(2, 0);
  m.touch_y.assign(2, 0);
  OrderStats st;
  ASSERT_EQ(verdict(m, 2, true, &st).with_push, int{kGraspable});
  expect_same_verdicts(m, "unreachable push");
}

// The early verdict skips the stricter stages for most of Bedlam's solutions, and says so; the
// failures it counts are the ones the stages would have left.
TEST(PlanSearchSpeed, BedlamPrefixSkipsTheStricterStagesWhereTheVerdictIsFinal) {
  const Figure& f = *find_figure("bedlam");
  const PartSet& parts = find_puzzle(f.puzzle)->parts;
  PlanOptions o;
  o.boredom = false;
  o.threads = 1;
  o.max_solutions = 2000;
  const PlanResult r =
      plan_assembly(f.shape, parts, default_layout(parts), RobotSettings{}, o, nullptr);
  EXPECT_EQ(r.solutions_examined, 2000u);
  EXPECT_GT(r.strict_stages_skipped, 0u);
  uint64_t at_most_fingers = 0;
  for (Failure g : {Failure::path, Failure::support, Failure::finger_clearance})
    at_most_fingers += r.failures[static_cast<int>(g)];
  // Skipped ones end at finger_clearance or below; the stages can add more there.
  EXPECT_LE(r.strict_stages_skipped, at_most_fingers);
}

}  // namespace
}  // namespace somaplan::detail
