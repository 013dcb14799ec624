// Benchmarks of the general solution finder.
//
// Every family runs a baseline in the same process, and the summary at the end prints each
// run's time as a ratio to its baseline, so that figures from a noisy shared machine can be
// compared. Counters: nodes (placements made), mems (placement-fit tests), ns per node, nodes
// per solution.
//
//   build/bin/solver_bench                                  # everything but the Bedlam census
//   build/bin/solver_bench --benchmark_filter=Bedlam        # the Bedlam cube, 19186 classes
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_figures.h"
#include "ratio_reporter.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan {
namespace {

using bench::figure;
using bench::parts_of;

void run(benchmark::State& state, const char* shape, SolveMode mode, SolverOptions options) {
  const Figure& f = figure(shape);
  SolveStats st;
  double search_seconds = 0;
  for (auto _ : state) {
    st = solve(f.shape, parts_of(f), mode, options, nullptr, {});
    search_seconds += st.seconds;
    benchmark::DoNotOptimize(st.solutions);
  }
  state.counters["solutions"] = static_cast<double>(st.solutions);
  state.counters["nodes"] = static_cast<double>(st.nodes);
  state.counters["mems"] = static_cast<double>(st.placements_tried);
  state.counters["nodes_per_solution"] =
      st.solutions ? static_cast<double>(st.nodes) / st.solutions : 0;
  // Search time (after the parts expansion) per node, averaged over the iterations.
  state.counters["ns_per_node"] =
      st.nodes ? search_seconds * 1e9 / (static_cast<double>(st.nodes) * state.iterations()) : 0;
}

SolverOptions with(int threads, bool orbits = true) {
  SolverOptions o;
  o.threads = threads;
  o.expand_orbits = orbits;
  return o;
}

// The cube's 240 classes: 1 and 2 threads; baseline = every optimisation off, 1 thread.
void BM_CubeDistinct_Baseline(benchmark::State& s) {
  SolverOptions o = with(1);
  o.check_walled_off_regions = false;
  o.fewest_alternatives_first = false;
  o.sticking_up_first = false;
  run(s, "cube", SolveMode::distinct, o);
}
void BM_CubeDistinct_1Thread(benchmark::State& s) {
  run(s, "cube", SolveMode::distinct, with(1));
}
void BM_CubeDistinct_2Threads(benchmark::State& s) {
  run(s, "cube", SolveMode::distinct, with(2));
}

// All 11520: baseline = direct search of every fixed-position solution on one thread.
void BM_CubeAll_Baseline(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(1, false));
}
void BM_CubeAll_Direct2Threads(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(2, false));
}
void BM_CubeAll_Orbits1Thread(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(1));
}
void BM_CubeAll_Orbits2Threads(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(2));
}

// Each optimisation switched off on its own (direct count, one thread, so nodes compare).
void BM_CubeAblation_Baseline(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(1, false));
}
void BM_CubeAblation_NoRegions(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.check_walled_off_regions = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeAblation_NoFewestFirst(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.fewest_alternatives_first = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeAblation_NoStickingUpFirst(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.sticking_up_first = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeAblation_KeepSymmetricRotations(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.remove_symmetric_rotations = false;
  run(s, "cube", SolveMode::count, o);
}

// The first solution of the Bedlam cube, and (filtered in by name) all 19186 classes.
void BM_BedlamFirst(benchmark::State& s) {
  run(s, "bedlam", SolveMode::first, with(1));
}
void BM_BedlamDistinct_2Threads(benchmark::State& s) {
  run(s, "bedlam", SolveMode::distinct, with(2));
}

BENCHMARK(BM_CubeDistinct_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeDistinct_1Thread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeDistinct_2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CubeAll_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAll_Direct2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CubeAll_Orbits1Thread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAll_Orbits2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CubeAblation_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAblation_NoRegions)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAblation_NoFewestFirst)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAblation_NoStickingUpFirst)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeAblation_KeepSymmetricRotations)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BedlamFirst)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BedlamDistinct_2Threads)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace somaplan

int main(int argc, char** argv) {
  // The Bedlam census takes about a minute: run it only when asked for by name.
  std::vector<char*> args(argv, argv + argc);
  bool filtered = false;
  for (char* a : args) filtered |= std::string(a).rfind("--benchmark_filter", 0) == 0;
  static char default_filter[] = "--benchmark_filter=-BM_BedlamDistinct";
  if (!filtered) args.push_back(default_filter);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  somaplan::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
