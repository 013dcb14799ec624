// Bedlam's plans executed as motion (issue 11's last finding): 13 parts, 4 layers, pads up to 7
// deep, tilted gets. The plans are found with a solution limit, not a deadline, on one thread,
// so that they are the same on every machine. Among them were plans the cell faulted on only by
// round-off ("M topples after the push", "released T falls 4.76 mm"; world_test.cc has each,
// since closing_pads.h now refuses M's plan too) and, further down, real topples.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>

#include "sim_support.h"

namespace somaplan {
namespace {

// Bedlam's best_k best plans among its first max_solutions solutions, on one thread and with no
// boredom, so that the plan set is the same on every machine.
PlanResult plan_bedlam(const RobotSettings& robot, int best_k, uint64_t max_solutions) {
  const Figure* f = find_figure("bedlam");
  const Puzzle* puzzle = f == nullptr ? nullptr : find_puzzle(f->puzzle);
  if (puzzle == nullptr) throw std::runtime_error("no bedlam figure or puzzle");
  PlanOptions options;
  options.best_k = best_k;
  options.boredom = false;
  options.max_solutions = max_solutions;
  options.threads = 1;
  return plan_assembly(f->shape, puzzle->parts, default_layout(puzzle->parts), robot, options,
                       nullptr);
}

TEST(SimBedlam, PlansWithinASolutionLimitBuildTheCubeUnderThreeRobots) {
  int runs = 0;
  for (const auto& [robot_name, robot] : testing::sim_robots()) {
    const PlanResult planned = plan_bedlam(robot, 12, 3000);
    ASSERT_FALSE(planned.plans.empty()) << robot_name;
    for (size_t i = 0; i < planned.plans.size(); ++i) {
      const std::string what = "bedlam plan " + std::to_string(i) + ", " + robot_name;
      const sim::RunResult r = testing::simulate(planned.plans[i]);
      EXPECT_TRUE(r.ok) << what << ": " << r.fault;
      EXPECT_EQ(r.built, sorted(planned.plans[i].target.cells)) << what;
      ++runs;
    }
  }
  EXPECT_GE(runs, 12);
}

// Further down the ranking some Bedlam plans really faulted while zvpaticube closes the pads: a
// pat drives the parts under an upper part to their closed place while the upper part, not met
// by that pat, stays at its pads: F or X was left on a strip 0.075 cubit wide, its centre 0.4
// cubit beyond it, and toppled ("F topples after the push"; planner/src/assemble/closing_pads.h).
TEST(SimBedlam, TheBestPlansOfFortyThousandSolutionsBuild) {
  const PlanResult planned = plan_bedlam(RobotSettings{}, 60, 40000);
  ASSERT_GE(planned.plans.size(), 30u);
  for (size_t i = 0; i < planned.plans.size(); ++i) {
    const sim::RunResult r = testing::simulate(planned.plans[i]);
    EXPECT_TRUE(r.ok) << "bedlam plan " << i << ": " << r.fault;
  }
}

}  // namespace
}  // namespace somaplan
