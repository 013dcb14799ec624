// The simulated work cell's speed: the cube's whole module executed as motion (every motion
// swept against every body, grips, releases, pushes, the final check), in motions per second,
// and as a ratio to reading the module (parse only) and to reading its plan back
// (plan_from_val2), both in the same process.
#include <benchmark/benchmark.h>

#include "adept_sim/val2/program.h"
#include "adept_sim/world/run.h"
#include "ratio_reporter.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"
#include "somaplan/val2/val2.h"

namespace {

using namespace somaplan;

struct Cube {
  Plan plan;
  std::string module;
  std::vector<val2::Program> programs;
};

const Cube& cube() {
  static const Cube c = [] {
    const Figure* f = find_figure("cube");
    const Puzzle* p = find_puzzle(f->puzzle);
    Cube c;
    c.plan = plan_assembly(f->shape, p->parts, default_layout(p->parts), RobotSettings{},
                           PlanOptions{}, nullptr)
                 .plans.at(0);
    c.module = val2_for_plan(c.plan, c.plan.robot, true);
    c.programs = val2::parse_programs(c.module);
    return c;
  }();
  return c;
}

// Parse only: the module's text into programs.
void BM_CubeModule_Baseline(benchmark::State& state) {
  const Cube& c = cube();
  for (auto _ : state) benchmark::DoNotOptimize(val2::parse_programs(c.module));
}

// The plan the module describes, read back (what the cell is set up from).
void BM_CubeModule_ReadPlan(benchmark::State& state) {
  const Cube& c = cube();
  const Puzzle* p = find_puzzle("soma");
  const Layout layout = default_layout(p->parts);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        sim::plan_of_module(c.module, "plan", p->parts, layout, RobotSettings{}));
}

// The whole module executed as motion.
void BM_CubeModule_Execute(benchmark::State& state) {
  const Cube& c = cube();
  int64_t motions = 0;
  for (auto _ : state) {
    const sim::RunResult r = sim::run_module(c.programs, c.plan, sim::RunOptions{});
    if (!r.ok) state.SkipWithError(r.fault.c_str());
    motions += r.motions;
  }
  state.counters["motions/s"] =
      benchmark::Counter(static_cast<double>(motions), benchmark::Counter::kIsRate);
  state.counters["motions"] = benchmark::Counter(static_cast<double>(motions) / state.iterations());
}

// The same with the trace recorded (what --json costs).
void BM_CubeModule_ExecuteTraced(benchmark::State& state) {
  const Cube& c = cube();
  sim::RunOptions o;
  o.trace = true;
  int64_t motions = 0;
  for (auto _ : state) {
    const sim::RunResult r = sim::run_module(c.programs, c.plan, o);
    motions += r.motions;
  }
  state.counters["motions/s"] =
      benchmark::Counter(static_cast<double>(motions), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_CubeModule_Baseline)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CubeModule_ReadPlan)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CubeModule_Execute)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CubeModule_ExecuteTraced)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  somaplan::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
}
