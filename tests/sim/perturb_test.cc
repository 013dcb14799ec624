// The acquisition envelope (issue 11): each presented part may start displaced by up to half a
// cubit in x and y, and the pats (zpatget) and the double grip (zget) must bring every run to the
// same final cells. The slow test (all_figures_test.cc) does not perturb; this one does, on the
// presentations the pats once missed and on a few whole figures.
#include <gtest/gtest.h>

#include "sim_support.h"

namespace somaplan {
namespace {

using testing::sim_plans;
using testing::simulate;

// A part presented as an L (three cubies on the table) with the gripped cubie at a corner of
// its bounding box and one face of the box in another column: left and right in the cube's
// plans. zpatget must pat that face too, or an error toward it is never corrected.
TEST(SimPerturb, EachPartDisplacedTowardEveryCornerOfTheEnvelopeBuilds) {
  const Plan plan = sim_plans("cube", 1, {}).at(0);
  const std::string module = val2_for_plan(plan, plan.robot, true);
  int runs = 0, screws = 0;
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const std::string& part = plan.steps[i].part;
    screws += part == "left" || part == "right";
    for (const Eigen::Vector2d& corner :
         {Eigen::Vector2d(0.45, 0.45), Eigen::Vector2d(0.45, -0.45), Eigen::Vector2d(-0.45, 0.45),
          Eigen::Vector2d(-0.45, -0.45)}) {
      sim::RunOptions options;
      options.displacements.assign(plan.steps.size(), Eigen::Vector2d::Zero());
      options.displacements[i] = corner;
      const sim::RunResult r = simulate(plan, module, options);
      EXPECT_TRUE(r.ok) << part << " displaced (" << corner.x() << ", " << corner.y()
                        << ") cubit: " << r.fault;
      if (r.ok) {
        EXPECT_EQ(r.built, sorted(plan.target.cells)) << part;
      }
      ++runs;
    }
  }
  EXPECT_EQ(screws, 2) << "the cube's plan places left and right";
  EXPECT_EQ(runs, 28);
}

// Whole perturbed runs (every part displaced, as `adept-sim run --perturb N --seed S`) of a few
// figures' best plans all build their figure.
TEST(SimPerturb, PerturbedRunsOfAFewFiguresAllBuild) {
  for (const char* figure : {"cube", "steps", "chair", "tugboat"}) {
    const Plan plan = sim_plans(figure, 1, {}).at(0);
    const std::string module = val2_for_plan(plan, plan.robot, true);
    int built = 0;
    const int runs = 10;
    for (int seed = 1; seed <= runs; ++seed) {
      sim::RunOptions options;
      options.displacements = sim::envelope_displacements(plan.steps.size(), seed);
      const sim::RunResult r = simulate(plan, module, options);
      EXPECT_TRUE(r.ok) << figure << ", seed " << seed << ": " << r.fault;
      built += r.ok && r.built == sorted(plan.target.cells);
    }
    EXPECT_EQ(built, runs) << figure;
  }
}

}  // namespace
}  // namespace somaplan
