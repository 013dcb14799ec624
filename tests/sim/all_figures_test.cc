// Every shipped figure that has a plan, best three plans each, under the default robot and two
// others, executed as motion (labelled slow; SOMAPLAN_SLOW_TESTS=1 as CI sets it).
//
// Every plan builds its figure with no fault. Issue 11's two findings, once tolerated here, are
// fixed in the planner (stricter readings than RULES.md, plans still legal for the checker):
// - the last part's displaced pose must settle (planner/src/assemble/displaced_pose.h);
// - the puts must clear every part where it stands, pads included: no face to face contact
//   without a pad, no neighbour reaching into a finger cell (padded_clearance.h).
// The last finding, some of Bedlam's plans (13 parts, 4 layers) faulting with "M topples after
// the push" or "released T falls 4.76 mm", was the cell's round-off, not the plans: a contact
// hull of corners a few ulps apart, and a fall of exactly the allowance (world_test.cc;
// bedlam_test.cc runs Bedlam's plans found within a solution limit). Any fault fails the test.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim_support.h"

namespace somaplan {
namespace {

using testing::simulate;

TEST(SimAllFigures, EveryPlannedFigureExecutes) {
  if (std::getenv("SOMAPLAN_SLOW_TESTS") == nullptr) GTEST_SKIP() << "set SOMAPLAN_SLOW_TESTS=1";
  int built = 0, runs = 0, figures_planned = 0;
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
        ++runs;
        if (r.ok) {
          EXPECT_EQ(r.built, sorted(plans[i].target.cells)) << what;
          ++built;
        } else {
          ADD_FAILURE() << what << ": " << r.fault;
        }
      }
    }
  }
  std::printf("built %d of %d plan runs (%d figure runs)\n", built, runs, figures_planned);
  EXPECT_EQ(built, runs);
  EXPECT_GT(figures_planned, 0);
}

}  // namespace
}  // namespace somaplan
