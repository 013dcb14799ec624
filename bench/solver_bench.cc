// Benchmarks of the general solution finder.
//
// Every family runs a baseline in the same process, and the summary at the end prints each
// run's time as a ratio to its baseline, so that figures from a noisy shared machine can be
// compared. Counters: nodes (placements made), mems (placement-fit tests), ns per node, nodes
// per solution.
//
//   build/bin/solver_bench                                  # everything but the Bedlam census
//   build/bin/solver_bench --benchmark_filter=BM_Bedlam_    # Bedlam's 19186 classes, new vs old
//   build/bin/solver_bench --benchmark_filter=BedlamAblation  # each technique switched off
//   build/bin/solver_bench --benchmark_filter=BedlamFixed     # the 460,464 fixed solutions
//   build/bin/solver_bench --benchmark_filter='SomaFigures|CensusThreads'
//
// Families named *_Baseline with the source's search (source_search_options()) compare the
// solver before issue 13 with today's; the *Ablation families switch one technique off each.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_figures.h"
#include "ratio_reporter.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan {
namespace {

using bench::figure;
using bench::parts_of;

void counters(benchmark::State& state, const SolveStats& st, double search_seconds) {
  state.counters["solutions"] = static_cast<double>(st.solutions);
  state.counters["nodes"] = static_cast<double>(st.nodes);
  state.counters["mems"] = static_cast<double>(st.placements_tried);
  state.counters["nodes_per_solution"] =
      st.solutions ? static_cast<double>(st.nodes) / st.solutions : 0;
  // Search time (after the parts expansion) per node, averaged over the iterations.
  state.counters["ns_per_node"] =
      st.nodes ? search_seconds * 1e9 / (static_cast<double>(st.nodes) * state.iterations()) : 0;
  state.counters["dead_cells"] = static_cast<double>(st.dead_cells);
  state.counters["dead_parts"] = static_cast<double>(st.dead_parts);
}

void run(benchmark::State& state, const char* shape, SolveMode mode, const SolverOptions& options) {
  const Figure& f = figure(shape);
  SolveStats st;
  double search_seconds = 0;
  for (auto _ : state) {
    st = solve(f.shape, parts_of(f), mode, options, nullptr, {});
    search_seconds += st.seconds;
    benchmark::DoNotOptimize(st.solutions);
  }
  counters(state, st, search_seconds);
}

// Every Soma figure of the library counted (fixed-position solutions) in one run; the counters
// are the sums over the figures.
void run_soma_figures(benchmark::State& state, const SolverOptions& options) {
  SolveStats sum;
  double search_seconds = 0;
  int n = 0;
  for (auto _ : state) {
    sum = {};
    n = 0;
    for (const Figure& f : figures()) {
      if (f.puzzle != "soma") continue;
      const SolveStats st = solve(f.shape, parts_of(f), SolveMode::count, options, nullptr, {});
      sum.solutions += st.solutions;
      sum.nodes += st.nodes;
      sum.placements_tried += st.placements_tried;
      sum.dead_cells += st.dead_cells;
      sum.dead_parts += st.dead_parts;
      search_seconds += st.seconds;
      ++n;
    }
    benchmark::DoNotOptimize(sum.solutions);
  }
  counters(state, sum, search_seconds);
  state.counters["figures"] = n;
}

SolverOptions with(int threads, bool orbits = true) {
  SolverOptions o;
  o.threads = threads;
  o.expand_orbits = orbits;
  return o;
}

SolverOptions source(int threads, bool orbits = true) {
  SolverOptions o = source_search_options();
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

// The source's search against today's, same problem, same process.
void BM_CubeCore_Baseline(benchmark::State& s) {
  run(s, "cube", SolveMode::count, source(1, false));
}
void BM_CubeCore_Live(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(1, false));
}
void BM_CubeCoreDistinct_Baseline(benchmark::State& s) {
  run(s, "cube", SolveMode::distinct, source(1));
}
void BM_CubeCoreDistinct_Live(benchmark::State& s) {
  run(s, "cube", SolveMode::distinct, with(1));
}
void BM_CubeCoreDistinct_Live2Threads(benchmark::State& s) {
  run(s, "cube", SolveMode::distinct, with(2));
}

// All Soma figures of the library, every fixed-position solution, in one process (default
// options: orbit expansion, 2 threads).
void BM_SomaFigures_Baseline(benchmark::State& s) {
  run_soma_figures(s, source(2));
}
void BM_SomaFigures_Live(benchmark::State& s) {
  run_soma_figures(s, with(2));
}
void BM_SomaFigures_Live1Thread(benchmark::State& s) {
  run_soma_figures(s, with(1));
}

// The cube's census (every solution through every planning stage) on one thread against two,
// same process: the census's speed-up from the second core.
void census_on(benchmark::State& state, int threads) {
  const Figure& f = figure("cube");
  const PartSet& parts = parts_of(f);
  const Layout layout = default_layout(parts);
  Census c;
  for (auto _ : state) c = census(f.shape, parts, layout, RobotSettings{}, nullptr, threads);
  state.counters["solutions"] = static_cast<double>(c.fixed_solutions);
  state.counters["assemblable"] = static_cast<double>(c.assemblable.back());
}
void BM_CensusThreads_Baseline(benchmark::State& s) {
  census_on(s, 1);
}
void BM_CensusThreads_Two(benchmark::State& s) {
  census_on(s, 2);
}

// Today's core with each technique switched off on its own (cube, direct count, one thread).
void BM_CubeLiveAblation_Baseline(benchmark::State& s) {
  run(s, "cube", SolveMode::count, with(1, false));
}
void BM_CubeLiveAblation_StaticOrder(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.fewest_live_options = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeLiveAblation_NoPartBranching(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.branch_on_parts = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeLiveAblation_WithRegions(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.check_walled_off_regions = !o.check_walled_off_regions;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeLiveAblation_Scalar(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.simd = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeLiveAblation_TwoWords(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.one_word_fast_path = false;
  run(s, "cube", SolveMode::count, o);
}
void BM_CubeLiveAblation_NoBitColumns(benchmark::State& s) {
  SolverOptions o = with(1, false);
  o.bit_columns = false;
  run(s, "cube", SolveMode::count, o);
}

// The first solution of the Bedlam cube, and (filtered in by name) all 19186 classes: the
// source's search as the baseline (about 100 s), today's on 2 threads and on 1.
void BM_BedlamFirst(benchmark::State& s) {
  run(s, "bedlam", SolveMode::first, with(1));
}
void BM_Bedlam_Baseline(benchmark::State& s) {
  run(s, "bedlam", SolveMode::distinct, source(2));
}
void BM_Bedlam_Live2Threads(benchmark::State& s) {
  run(s, "bedlam", SolveMode::distinct, with(2));
}
void BM_Bedlam_Live1Thread(benchmark::State& s) {
  run(s, "bedlam", SolveMode::distinct, with(1));
}

// Bedlam's 460,464 fixed-position solutions: by orbits (what `somaplan solve --count` does),
// and searched for directly (what a plan search over every solution needs when it filters
// orientations, so that orbits cannot be used). Baseline: the orbit count.
void BM_BedlamFixed_Baseline(benchmark::State& s) {
  run(s, "bedlam", SolveMode::count, with(2));
}
void BM_BedlamFixed_Direct(benchmark::State& s) {
  run(s, "bedlam", SolveMode::count, with(2, false));
}

// Bedlam's 19186 classes on 2 threads with each technique switched off on its own.
void BM_BedlamAblation_Baseline(benchmark::State& s) {
  run(s, "bedlam", SolveMode::distinct, with(2));
}
void BM_BedlamAblation_StaticOrder(benchmark::State& s) {
  SolverOptions o = with(2);
  o.fewest_live_options = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_NoPartBranching(benchmark::State& s) {
  SolverOptions o = with(2);
  o.branch_on_parts = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_WithRegions(benchmark::State& s) {
  SolverOptions o = with(2);
  o.check_walled_off_regions = !o.check_walled_off_regions;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_Scalar(benchmark::State& s) {
  SolverOptions o = with(2);
  o.simd = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_TwoWords(benchmark::State& s) {
  SolverOptions o = with(2);
  o.one_word_fast_path = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_NoBitColumns(benchmark::State& s) {
  SolverOptions o = with(2);
  o.bit_columns = false;  // every node narrows lists (the AVX2 path)
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_NoSealedPockets(benchmark::State& s) {
  SolverOptions o = with(2);
  o.sealed_pocket_cut = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_CountsTo8(benchmark::State& s) {
  SolverOptions o = with(2);
  o.exact_counts_to_16 = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_OldSymmetryPart(benchmark::State& s) {
  SolverOptions o = with(2);
  o.fewest_orbit_representatives = false;
  run(s, "bedlam", SolveMode::distinct, o);
}
void BM_BedlamAblation_RootSplit(benchmark::State& s) {
  SolverOptions o = with(2);
  o.split_tasks = 2;  // as good as splitting at the root: the symmetry representatives only
  run(s, "bedlam", SolveMode::distinct, o);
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
BENCHMARK(BM_CubeCore_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeCore_Live)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeCoreDistinct_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeCoreDistinct_Live)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeCoreDistinct_Live2Threads)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SomaFigures_Baseline)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SomaFigures_Live)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SomaFigures_Live1Thread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CensusThreads_Baseline)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CensusThreads_Two)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CubeLiveAblation_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_StaticOrder)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_NoPartBranching)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_WithRegions)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_Scalar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_TwoWords)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeLiveAblation_NoBitColumns)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BedlamFirst)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Bedlam_Baseline)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Bedlam_Live2Threads)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_Bedlam_Live1Thread)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_Baseline)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_StaticOrder)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_NoPartBranching)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_BedlamAblation_WithRegions)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_Scalar)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_TwoWords)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_NoBitColumns)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_NoSealedPockets)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_BedlamAblation_CountsTo8)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_OldSymmetryPart)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_BedlamFixed_Baseline)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamFixed_Direct)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_BedlamAblation_RootSplit)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace somaplan

int main(int argc, char** argv) {
  // The Bedlam families take minutes (the source's search alone about 100 s): run them only
  // when asked for by name.
  std::vector<char*> args(argv, argv + argc);
  bool filtered = false;
  for (char* a : args) filtered |= std::string(a).rfind("--benchmark_filter", 0) == 0;
  static char default_filter[] = "--benchmark_filter=-BM_Bedlam(_|Ablation|Fixed)";
  if (!filtered) args.push_back(default_filter);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  somaplan::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
