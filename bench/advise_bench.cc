// Presentation advice (advise.h) against planning with the default layout, in the same process.
//
// BM_Advice_Baseline: plan_assembly on the cube with the defaults (the best plan, every one of
// the 11520 solutions examined), what a job costs without advice.
// BM_Advice_Cube: the advice for the cube from nothing (pose tables built, then the search; the
// defaults work, so it stops at the first default-assemblable solution).
// BM_Advice_CubeNoPush: the exhaustive case: without the last-part push no layout assembles the
// cube (RULES.md 8: 0 solutions have an order without it), so every solution is examined.
// BM_Advice_PoseTables: the target-independent half alone (once per robot setting).
// BM_Advice_Arch: a figure only advice makes buildable (the zed moved).
#include <benchmark/benchmark.h>

#include "ratio_reporter.h"
#include "somaplan/advise/advise.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"

namespace {

using namespace somaplan;

const PartSet& soma() {
  static const PartSet parts = find_puzzle("soma")->parts;
  return parts;
}

const Shape& shape(const char* name) {
  return find_figure(name)->shape;
}

void BM_Advice_Baseline(benchmark::State& state) {
  const Layout layout = default_layout(soma());
  for (auto _ : state) {
    PlanResult r =
        plan_assembly(shape("cube"), soma(), layout, RobotSettings{}, PlanOptions{}, nullptr);
    benchmark::DoNotOptimize(r.plans.size());
  }
}

void advise_bench(benchmark::State& state, const char* figure, RobotSettings robot) {
  for (auto _ : state) {
    const PoseTables t = build_pose_tables(soma(), robot);
    const Advice a = advise(shape(figure), t, AdviceOptions{}, nullptr);
    benchmark::DoNotOptimize(a.layout.size());
    state.counters["solutions"] = static_cast<double>(a.solutions_examined);
  }
}

void BM_Advice_Cube(benchmark::State& state) {
  advise_bench(state, "cube", RobotSettings{});
}

void BM_Advice_CubeNoPush(benchmark::State& state) {
  RobotSettings robot;
  robot.allow_last_push = false;
  advise_bench(state, "cube", robot);
}

void BM_Advice_Arch(benchmark::State& state) {
  advise_bench(state, "arch", RobotSettings{});
}

void BM_Advice_PoseTables(benchmark::State& state) {
  for (auto _ : state) {
    const PoseTables t = build_pose_tables(soma(), RobotSettings{});
    benchmark::DoNotOptimize(t.poses.size());
  }
}

}  // namespace

BENCHMARK(BM_Advice_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Advice_Cube)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Advice_CubeNoPush)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Advice_Arch)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Advice_PoseTables)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  somaplan::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
