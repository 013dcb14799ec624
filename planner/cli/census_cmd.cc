// somaplan census: every fixed-position solution of a shape through every planning stage, on
// both cores. When stderr is a terminal, a progress line is drawn there while it runs.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "assembly_args.h"
#include "commands.h"
#include "progress.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/solve/solver.h"

namespace somaplan::cli {

namespace {

struct CensusOptions {
  AssemblyOptions problem;
  bool json = false;
  int threads = SolverOptions{}.threads;
};

int run_census(const CensusOptions& o) {
  const AssemblyProblem problem = load_assembly_problem(o.problem);
  const bool json = o.json;
  PlanControl control;
  Census c;
  {
    ProgressLine progress(true, [&control](double seconds) {
      const double n = static_cast<double>(control.solutions_examined.load());
      return "census: " + ProgressLine::si(n) + " solutions examined, " +
             ProgressLine::si(n / std::max(seconds, 1e-3)) + " per second";
    });
    c = census(problem.target, problem.parts, problem.layout, problem.robot, &control, o.threads);
  }
  if (json) {
    nlohmann::json j;
    j["shape"] = problem.target.name;
    j["fixed_solutions"] = c.fixed_solutions;
    j["put_graspable_no_push"] = c.put_graspable_no_push;
    j["put_graspable_with_push"] = c.put_graspable_with_push;
    j["pad_cycle"] = c.pad_cycle;
    j["assemblable"] = c.assemblable;
    nlohmann::json f = nlohmann::json::object();
    for (size_t i = 0; i < c.failures.size(); ++i)
      f[to_string(static_cast<Failure>(i))] = c.failures[i];
    j["failures"] = f;
    j["nodes"] = c.nodes;
    j["entries_tried"] = c.entries_tried;
    j["solver_nodes"] = c.solver_nodes;
    j["seconds"] = c.seconds;
    // ordering is summed over the threads that ran it (thread-seconds, not wall time).
    j["stage_seconds"] = {{"regrasp", c.regrasp_seconds}, {"ordering", c.ordering_seconds}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: %llu fixed-position solutions\n", problem.target.name.c_str(),
              static_cast<unsigned long long>(c.fixed_solutions));
  std::printf("  an order with valid put grasps: %llu without the last-part push, %llu with it\n",
              static_cast<unsigned long long>(c.put_graspable_no_push),
              static_cast<unsigned long long>(c.put_graspable_with_push));
  for (size_t m = 0; m < c.assemblable.size(); ++m)
    std::printf("  assemblable with at most %zu manipulation(s) per part: %llu\n", m,
                static_cast<unsigned long long>(c.assemblable[m]));
  std::printf("  pad cycles: %llu\n", static_cast<unsigned long long>(c.pad_cycle));
  std::printf("  verdicts:");
  for (size_t i = 0; i < c.failures.size(); ++i)
    std::printf(" %s %llu", to_string(static_cast<Failure>(i)),
                static_cast<unsigned long long>(c.failures[i]));
  std::printf(
      "\n  %llu ordering states, %llu solver nodes; %.3f s (regrasp %.4f, ordering %.3f "
      "thread-seconds)\n",
      static_cast<unsigned long long>(c.nodes), static_cast<unsigned long long>(c.solver_nodes),
      c.seconds, c.regrasp_seconds, c.ordering_seconds);
  return 0;
}

}  // namespace

Run census_command(CLI::App& cmd) {
  auto o = std::make_shared<CensusOptions>();
  add_assembly_options(cmd, o->problem);
  cmd.add_flag("--json", o->json, "the counts as JSON");
  cmd.add_option("--threads", o->threads, "threads the solver and the planning stages run on")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  return [o] { return run_census(*o); };
}

}  // namespace somaplan::cli
