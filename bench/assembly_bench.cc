// Benchmarks of the assembly planner.
//
// Families, each with a baseline run in the same process; the summary at the end prints each
// run's time as a ratio to its family's baseline (figures from a noisy shared machine compare):
//  - BM_CubeOrders_*: the ordering stage alone over all 11520 cube solutions (collected once,
//    outside the timing), from the plain depth-first search over orders (baseline) through the
//    memo, the dead-part rule with backjumping, to the subset dynamic programs.
//  - BM_Census_*: the whole census (solver included) of four figures; baseline the cube.
//  - BM_FirstPlan_*: the first checked plan; BM_BestPlan_*: the best plan, complete search.
//  - BM_Regrasp_Soma: the regrasp tables of the seven parts.
//  - BM_PlanSearch_*: the complete best-plan search (issue 13): the cube on one thread
//    (baseline) and on two, and Bedlam's whole search on two (one iteration: minutes of CPU;
//    run it alone, --benchmark_filter=PlanSearch_Bedlam$). Counters: solver nodes, solutions
//    examined and rejected early (unreachable orientation), solutions per second.
//    BM_PlanSearch_BedlamPrefix: Bedlam's first 20000 solutions on one thread (seconds).
//
//   build-asm/bin/assembly_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "../planner/src/assemble/ordering.h"
#include "../planner/src/assemble/regrasp.h"
#include "bench_figures.h"
#include "ratio_reporter.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan {
namespace {

using bench::figure;
using bench::parts_of;

// The cube's solutions and regrasp tables, built once.
struct CubeData {
  Shape cube;
  PartSet parts;
  std::vector<detail::PartRegrasp> regrasp;
  std::vector<Solution> solutions;
  std::vector<detail::SolutionModel> models;
};

const CubeData& cube_data() {
  static const CubeData data = [] {
    CubeData d;
    d.cube = figure("cube").shape;
    d.parts = soma_parts();
    Layout layout = default_layout(d.parts);
    for (size_t i = 0; i < d.parts.size(); ++i)
      d.regrasp.push_back(detail::build_regrasp(d.parts[i], layout[i], RobotSettings{}));
    SolverOptions so;
    so.threads = 1;
    solve(d.cube, d.parts, SolveMode::all, so, nullptr, [&](const Solution& s) {
      d.solutions.push_back(s);
      return true;
    });
    for (const Solution& s : d.solutions)
      d.models.push_back(detail::build_model(d.cube, d.parts, s, d.regrasp));
    return d;
  }();
  return data;
}

void order_counters(benchmark::State& state, const OrderStats& st, uint64_t found) {
  const double it = static_cast<double>(state.iterations());
  state.counters["assemblable"] = static_cast<double>(found);
  state.counters["states"] = st.states / it;
  state.counters["entries"] = st.entries_tried / it;
  state.counters["memo_hits"] = st.memo_hits / it;
  state.counters["dead_prunes"] = st.dead_part_prunes / it;
  state.counters["backjumps"] = st.backjumps / it;
  state.counters["skipped"] = st.levels_skipped / it;
}

void first_orders(benchmark::State& state, detail::SearchOptions options) {
  const CubeData& d = cube_data();
  OrderStats st;
  uint64_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const detail::SolutionModel& m : d.models) {
      detail::Order o;
      found += detail::first_order(m, 2, true, 0, &o, &st, options);
    }
  }
  order_counters(state, st, found);
}

void BM_CubeOrders_Baseline(benchmark::State& s) {
  first_orders(s, {detail::DeadParts::off, false});
}
void BM_CubeOrders_Memo(benchmark::State& s) {
  first_orders(s, {detail::DeadParts::off, true});
}
void BM_CubeOrders_MemoBackjump(benchmark::State& s) {
  first_orders(s, {detail::DeadParts::at_dead_end, true});
}
void BM_CubeOrders_MemoEagerDeadParts(benchmark::State& s) {
  first_orders(s, {detail::DeadParts::eager, true});
}
void BM_CubeOrders_BestDP(benchmark::State& s) {
  const CubeData& d = cube_data();
  OrderStats st;
  uint64_t found = 0;
  for (auto _ : s) {
    found = 0;
    for (const detail::SolutionModel& m : d.models) {
      detail::Order o;
      found += detail::best_order(m, 2, true, 0, &o, &st);
    }
  }
  order_counters(s, st, found);
}
void BM_CubeOrders_VerdictDP(benchmark::State& s) {
  const CubeData& d = cube_data();
  OrderStats st;
  uint64_t found = 0;
  for (auto _ : s) {
    found = 0;
    for (const detail::SolutionModel& m : d.models)
      found += detail::verdict(m, 2, true, &st).with_push > detail::kGraspable;
  }
  order_counters(s, st, found);
}
// The per-solution relations (masks) that every search above starts from.
void BM_CubeOrders_BuildModels(benchmark::State& s) {
  const CubeData& d = cube_data();
  for (auto _ : s) {
    for (const Solution& sol : d.solutions)
      benchmark::DoNotOptimize(detail::build_model(d.cube, d.parts, sol, d.regrasp));
  }
}

void census_of(benchmark::State& state, const char* name) {
  const Figure& f = figure(name);
  const PartSet& parts = parts_of(f);
  Layout layout = default_layout(parts);
  Census c;
  for (auto _ : state) c = census(f.shape, parts, layout, RobotSettings{}, nullptr);
  state.counters["solutions"] = static_cast<double>(c.fixed_solutions);
  state.counters["assemblable"] = static_cast<double>(c.assemblable.back());
  state.counters["states"] = static_cast<double>(c.nodes);
  state.counters["entries"] = static_cast<double>(c.entries_tried);
}
void BM_Census_Baseline(benchmark::State& s) {
  census_of(s, "cube");
}
void BM_Census_Tower(benchmark::State& s) {
  census_of(s, "tower");
}
void BM_Census_Skyscraper(benchmark::State& s) {
  census_of(s, "skyscraper");
}
void BM_Census_Diabolical(benchmark::State& s) {
  census_of(s, "diabolical");
}

void plan_of(benchmark::State& state, const char* name, bool first) {
  const Figure& f = figure(name);
  const PartSet& parts = parts_of(f);
  Layout layout = default_layout(parts);
  PlanOptions o;
  o.first_found = first;
  o.boredom = false;
  PlanResult r;
  for (auto _ : state) r = plan_assembly(f.shape, parts, layout, RobotSettings{}, o, nullptr);
  if (r.plans.empty()) state.SkipWithError("no plan");
  state.counters["solutions"] = static_cast<double>(r.solutions_examined);
  state.counters["manipulations"] = r.plans.empty() ? -1 : r.plans[0].stats.manipulations;
  state.counters["placements_removed"] = static_cast<double>(r.placements_removed);
  state.counters["order_states"] = static_cast<double>(r.order.states);
  state.counters["regrasp_us"] = r.regrasp_seconds * 1e6;
}
// Baseline of the plan family: the complete best-plan search of the cube.
void BM_Plan_Baseline(benchmark::State& s) {
  plan_of(s, "cube", false);
}
void BM_Plan_FirstCube(benchmark::State& s) {
  plan_of(s, "cube", true);
}
void BM_Plan_FirstTower(benchmark::State& s) {
  plan_of(s, "tower", true);
}
void BM_Plan_FirstSkyscraper(benchmark::State& s) {
  plan_of(s, "skyscraper", true);
}
void BM_Plan_FirstSteps(benchmark::State& s) {
  plan_of(s, "steps", true);
}
void BM_Plan_BestTower(benchmark::State& s) {
  plan_of(s, "tower", false);
}

void BM_Regrasp_Soma(benchmark::State& s) {
  PartSet parts = soma_parts();
  Layout layout = default_layout(parts);
  size_t nodes = 0;
  for (auto _ : s) {
    nodes = 0;
    for (size_t i = 0; i < parts.size(); ++i)
      nodes += detail::build_regrasp(parts[i], layout[i], RobotSettings{}).nodes.size();
  }
  s.counters["held_poses"] = static_cast<double>(nodes);
}

BENCHMARK(BM_CubeOrders_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_Memo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_MemoBackjump)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_MemoEagerDeadParts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_BestDP)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_VerdictDP)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeOrders_BuildModels)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Census_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Census_Tower)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Census_Skyscraper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Census_Diabolical)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_FirstCube)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_FirstTower)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_FirstSkyscraper)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_FirstSteps)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Plan_BestTower)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Regrasp_Soma)->Unit(benchmark::kMicrosecond);
// The complete best-plan search of name on threads threads.
void plan_search(benchmark::State& state, const char* name, int threads) {
  const Figure& f = figure(name);
  const PartSet& parts = parts_of(f);
  Layout layout = default_layout(parts);
  PlanOptions o;
  o.boredom = false;
  o.threads = threads;
  PlanResult r;
  for (auto _ : state) r = plan_assembly(f.shape, parts, layout, RobotSettings{}, o, nullptr);
  if (!r.complete || r.plans.empty()) state.SkipWithError("the search did not end complete");
  state.counters["solver_nodes"] = static_cast<double>(r.solver_nodes);
  state.counters["solutions"] = static_cast<double>(r.solutions_examined);
  state.counters["rejected_early"] = static_cast<double>(r.solutions_unreachable);
  state.counters["solutions_per_s"] =
      static_cast<double>(r.solutions_examined + r.solutions_unreachable) / r.seconds;
  state.counters["ordering_s"] = r.ordering_seconds;
  state.counters["manipulations"] = r.plans.empty() ? -1 : r.plans[0].stats.manipulations;
}
void BM_PlanSearch_Baseline(benchmark::State& s) {
  plan_search(s, "cube", 1);
}
void BM_PlanSearch_Cube2Threads(benchmark::State& s) {
  plan_search(s, "cube", 2);
}
void BM_PlanSearch_Bedlam(benchmark::State& s) {
  plan_search(s, "bedlam", 2);
}
// A fixed prefix of Bedlam's plan search on one thread (the same solutions every run): where
// the per-solution stages' time goes, without minutes of CPU. Counters: the per-solution cost
// of the stages and how many solutions the early verdict spared the stricter stages.
void BM_PlanSearch_BedlamPrefix(benchmark::State& state) {
  const Figure& f = figure("bedlam");
  const PartSet& parts = parts_of(f);
  Layout layout = default_layout(parts);
  PlanOptions o;
  o.boredom = false;
  o.threads = 1;
  o.max_solutions = 20000;
  PlanResult r;
  for (auto _ : state) r = plan_assembly(f.shape, parts, layout, RobotSettings{}, o, nullptr);
  if (r.solutions_examined != o.max_solutions) state.SkipWithError("fewer solutions than asked");
  state.counters["solutions"] = static_cast<double>(r.solutions_examined);
  state.counters["stages_us_per_solution"] = 1e6 * r.ordering_seconds / r.solutions_examined;
  state.counters["strict_stages_skipped"] = static_cast<double>(r.strict_stages_skipped);
  state.counters["closure_prunes"] = static_cast<double>(r.order.closure_prunes);
  state.counters["plans"] = static_cast<double>(r.plans.size());
}
BENCHMARK(BM_PlanSearch_Baseline)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlanSearch_Cube2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlanSearch_Bedlam)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_PlanSearch_BedlamPrefix)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace somaplan

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  somaplan::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
