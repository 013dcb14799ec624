// The planner's anytime side (issue 13): the best plans do not depend on the order solutions
// arrive in (a total order on plans), each new best list is handed over as it is found, and
// the progress it reports only goes up.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <thread>

#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan {
namespace {

Shape figure(const char* name) {
  const Figure* f = find_figure(name);
  EXPECT_NE(f, nullptr) << name;
  return f->shape;
}

// A plan as JSON without the arrival index (which solution of the run it came from).
std::string identity(Plan p) {
  p.stats.solution_index = 0;
  return plan_to_json(p).dump();
}

int pads(const Plan& p) {
  int n = 0;
  for (const Step& s : p.steps) n += s.pad_x + s.pad_y;
  return n;
}

// The documented ranking (assembly.h), written out again from its words.
bool ranks_before(const Plan& a, const Plan& b) {
  return std::tuple(a.stats.manipulations, a.stats.pushes, pads(a), plan_key(a)) <
         std::tuple(b.stats.manipulations, b.stats.pushes, pads(b), plan_key(b));
}

PlanResult plan(const char* name, int best_k, int threads, PlanControl* control = nullptr) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.best_k = best_k;
  o.threads = threads;
  return plan_assembly(figure(name), parts, default_layout(parts), RobotSettings{}, o, control);
}

TEST(AnytimePlan, PlanKeyTellsSolutionsApartAndIsTheSameForTheSamePlan) {
  PlanResult r = plan("cube", 50, 2);
  ASSERT_EQ(r.plans.size(), 50u);
  for (size_t i = 0; i < r.plans.size(); ++i) {
    const std::vector<int> key = plan_key(r.plans[i]);
    ASSERT_EQ(key.size(), 27u);
    EXPECT_EQ(std::count(key.begin(), key.end(), -1), 0) << "every cell is covered";
    for (size_t j = 0; j < i; ++j) EXPECT_NE(key, plan_key(r.plans[j])) << i << " " << j;
  }
}

// The best plans are the first of all plans by the documented ranking, whatever the threads
// (so whatever the order the solver reports solutions in).
TEST(AnytimePlan, BestPlansAreTheSameOnOneThreadAndTwoAndFollowTheRanking) {
  for (const char* name : {"cube", "tower", "steps"}) {
    SCOPED_TRACE(name);
    const PlanResult all = plan(name, 16 * 1024, 2);
    ASSERT_EQ(all.status, PlanStatus::succeeded);
    ASSERT_TRUE(all.complete);
    std::vector<Plan> sorted = all.plans;
    std::stable_sort(sorted.begin(), sorted.end(), ranks_before);
    for (size_t i = 0; i < sorted.size(); ++i)
      ASSERT_EQ(identity(sorted[i]), identity(all.plans[i])) << "the list is not best first";
    for (int threads : {1, 2}) {
      const PlanResult best = plan(name, 8, threads);
      ASSERT_EQ(best.status, PlanStatus::succeeded);
      EXPECT_TRUE(best.complete);
      const size_t n = std::min<size_t>(8, sorted.size());
      ASSERT_EQ(best.plans.size(), n);
      for (size_t i = 0; i < n; ++i)
        EXPECT_EQ(identity(best.plans[i]), identity(sorted[i])) << "threads " << threads;
    }
  }
}

// Every best list handed over is best first, passes the checker, never shrinks, and the last
// one is the result; the progress counters only go up, work_fraction ends at 1.
TEST(AnytimePlan, EachNewBestListIsHandedOverAndProgressOnlyGoesUp) {
  PlanControl control;
  std::vector<std::vector<Plan>> lists;
  control.on_plans = [&](const std::vector<Plan>& best) { lists.push_back(best); };
  std::atomic<bool> done{false};
  std::vector<uint64_t> examined, found;
  std::vector<double> fractions;
  std::vector<int> stages;
  std::thread watcher([&] {
    while (!done.load()) {
      examined.push_back(control.solutions_examined.load());
      found.push_back(control.plans_found.load());
      fractions.push_back(control.work_fraction.load());
      stages.push_back(control.stage.load());
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const PlanResult r = plan("cube", 10, 2, &control);
  done = true;
  watcher.join();
  ASSERT_EQ(r.status, PlanStatus::succeeded);
  ASSERT_FALSE(lists.empty());
  size_t last_size = 0;
  for (const auto& list : lists) {
    EXPECT_GE(list.size(), last_size);
    EXPECT_LE(list.size(), 10u);
    last_size = list.size();
    for (size_t i = 0; i < list.size(); ++i) {
      EXPECT_FALSE(check_plan(list[i]).has_value());
      if (i > 0) {
        EXPECT_FALSE(ranks_before(list[i], list[i - 1])) << "not best first";
      }
    }
  }
  ASSERT_EQ(lists.back().size(), r.plans.size());
  for (size_t i = 0; i < r.plans.size(); ++i)
    EXPECT_EQ(identity(lists.back()[i]), identity(r.plans[i]));
  EXPECT_EQ(control.plans_found.load(), 10u) << "the plans kept, not every plan accepted";
  EXPECT_TRUE(std::is_sorted(examined.begin(), examined.end()));
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_EQ(control.work_fraction.load(), 1.0);
  EXPECT_EQ(control.solutions_examined.load(), r.solutions_examined);
  EXPECT_EQ(control.stage.load(), kStageDone);
  // regrasping -> solving -> done, never back.
  auto rank = [](int s) { return s == kStageRegrasping ? 0 : s == kStageSolving ? 1 : 2; };
  for (size_t i = 1; i < stages.size(); ++i) EXPECT_LE(rank(stages[i - 1]), rank(stages[i]));
}

TEST(AnytimePlan, OnlyACompleteSearchIsComplete) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.max_solutions = 100;
  PlanResult limited =
      plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, nullptr);
  EXPECT_FALSE(limited.complete);
  EXPECT_EQ(limited.solutions_examined, 100u) << "max_solutions counts exactly on two threads";
  o.max_solutions = 0;
  o.first_found = true;
  EXPECT_FALSE(
      plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, nullptr)
          .complete);
}

// The solutions the orbit search reports with an orientation no regrasp reaches are rejected
// before the ordering search, and the rest are the ones the direct search with the orientation
// filter finds: the same counts by reason as the census minus the unreachable ones.
TEST(AnytimePlan, UnreachableOrientationsAreRejectedBeforeOrdering) {
  PartSet parts = soma_parts();
  PlanOptions o;
  o.boredom = false;
  o.best_k = 1;
  o.threads = 2;
  // RULES.md alone (RULES.md 8's 4704), then the planner's default, stricter readings
  // (docs/assembly-planner.md, "Stricter than RULES.md": 640 of them settle and keep their pads).
  for (const bool rules_only : {true, false}) {
    o.settled_push = o.padded_clearance = o.stable_pad_closing = !rules_only;
    const PlanResult r =
        plan_assembly(figure("cube"), parts, default_layout(parts), RobotSettings{}, o, nullptr);
    EXPECT_GT(r.solutions_unreachable, 0u);
    EXPECT_EQ(r.solutions_examined + r.solutions_unreachable, 11520u);
    // Of the 640, those where a part could topple while the pads close are refused too.
    EXPECT_EQ(r.failures[static_cast<int>(Failure::none)] + r.unstable_closing,
              rules_only ? 4704u : 640u);
    if (!rules_only) {
      EXPECT_GT(r.unstable_closing, 0u);
    }
  }
}

}  // namespace
}  // namespace somaplan
