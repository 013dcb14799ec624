// Puts at the padded poses (planner/src/assemble/padded_clearance.h): with every part displaced
// by its pads (RULES.md 7), no put meets an earlier part face to face without a pad, and no
// neighbour reaches across into a finger cell. Issue 11's long_wall and high_wall plans did
// (`held vee cubie (1,0,0) hits zed cubie (1,0,1)`, `the finger -Y hits zed cubie`).
#include <gtest/gtest.h>

#include <string>

#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/input/library.h"

namespace somaplan {
namespace {

// The first conflict of a plan, judged from the plan alone (no planner code), or "".
std::string first_padded_conflict(const Plan& plan) {
  const double pad = plan.robot.pad_cubits;
  auto ov = [](double a, double b) { return std::min(a, b) + 1 - std::max(a, b); };
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const Step& s = plan.steps[i];
    const Cells& put = s.push ? s.push->displaced : s.final_cells;
    const double px = s.pad_x * pad, py = s.pad_y * pad;
    Cell g = s.put_grasp.cubie;
    if (s.push) g = g + (put.front() - s.final_cells.front());
    const Cell ax = s.put_grasp.axis == FingerAxis::x ? Cell{1, 0, 0} : Cell{0, 1, 0};
    for (size_t j = 0; j < i; ++j) {
      const Step& t = plan.steps[j];
      const double qx = t.pad_x * pad, qy = t.pad_y * pad;
      for (const Cell& e : t.final_cells) {
        for (const Cell& c : put) {
          if (c.z != e.z) continue;
          const double ox = ov(c.x + px, e.x + qx), oy = ov(c.y + py, e.y + qy);
          if ((ox > 1e-9 && oy > -1e-9) || (oy > 1e-9 && ox > -1e-9))
            return s.part + " meets " + t.part + " with no pad";
        }
        for (const Cell& fc : {g + ax, g - ax}) {
          if (fc.z != e.z) continue;
          const bool beside = s.put_grasp.axis == FingerAxis::x ? e.y != fc.y : e.x != fc.x;
          if (beside && ov(fc.x + px, e.x + qx) > 1e-9 && ov(fc.y + py, e.y + qy) > 1e-9)
            return t.part + " reaches into " + s.part + "'s finger cell";
        }
      }
    }
  }
  return "";
}

std::vector<Plan> best_plans(const char* figure, bool padded_clearance) {
  const PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.best_k = 3;
  o.padded_clearance = padded_clearance;
  return plan_assembly(find_figure(figure)->shape, parts, default_layout(parts), RobotSettings{}, o,
                       nullptr)
      .plans;
}

TEST(PaddedClearance, RulesAloneLetTheWallsTouchWithNoPad) {
  // The finding: RULES.md alone ranks such plans among the best three of both walls.
  for (const char* f : {"long_wall", "high_wall"}) {
    int conflicts = 0;
    for (const Plan& p : best_plans(f, false)) conflicts += !first_padded_conflict(p).empty();
    EXPECT_GT(conflicts, 0) << f;
  }
}

TEST(PaddedClearance, ThePlannerPutsNothingFaceToFaceWithoutAPad) {
  for (const char* f : {"long_wall", "high_wall", "cube", "tower", "steps", "fish_wall"}) {
    const std::vector<Plan> plans = best_plans(f, true);
    EXPECT_FALSE(plans.empty()) << f;
    for (const Plan& p : plans) {
      EXPECT_EQ(first_padded_conflict(p), "") << f << " solution " << p.stats.solution_index;
      EXPECT_FALSE(check_plan(p).has_value()) << f;  // still legal by RULES.md alone
    }
  }
}

TEST(PaddedClearance, RefusedSolutionsAreCounted) {
  const PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.best_k = 5000;
  o.settled_push = o.stable_pad_closing = false;
  const PlanResult strict = plan_assembly(find_figure("cube")->shape, parts, default_layout(parts),
                                          RobotSettings{}, o, nullptr);
  o.padded_clearance = false;
  const PlanResult rules = plan_assembly(find_figure("cube")->shape, parts, default_layout(parts),
                                         RobotSettings{}, o, nullptr);
  EXPECT_EQ(rules.plans.size(), 4704u);  // RULES.md 8
  EXPECT_EQ(strict.plans.size() + strict.padded_conflict, rules.plans.size());
}

}  // namespace
}  // namespace somaplan
