// somaplan census: every fixed-position solution of a shape through every planning stage, on
// both cores. When stderr is a terminal, a progress line is drawn there while it runs.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "assembly_args.h"
#include "commands.h"
#include "progress.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/core/options.h"
#include "somaplan/solve/solver.h"

namespace somaplan::cli {

namespace {

const char* kCensusUsage =
    "usage: somaplan census --shape NAME|--shape-file F [--parts NAME|--parts-file F]\n"
    "                       [--layout F] [--robot F] [--json] [--threads N]\n";

}  // namespace

int census_command(const Args& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::fputs(kCensusUsage, stdout);
      return 0;
    }
  }
  AssemblyProblem problem;
  std::vector<std::string> rest = parse_assembly_problem(args, &problem);
  bool json = false;
  int threads = SolverOptions{}.threads;
  for (size_t i = 0; i < rest.size(); ++i) {
    const std::string& a = rest[i];
    if (a == "--json") {
      json = true;
    } else if (a == "--threads" && i + 1 < rest.size()) {
      threads = static_cast<int>(parse_integer_option(a, rest[++i], 1, 256));
    } else {
      std::fputs(kCensusUsage, stderr);
      throw InputError("usage", a, "unknown option '" + a + "'");
    }
  }
  PlanControl control;
  Census c;
  {
    ProgressLine progress(true, [&control](double seconds) {
      const double n = static_cast<double>(control.solutions_examined.load());
      return "census: " + ProgressLine::si(n) + " solutions examined, " +
             ProgressLine::si(n / std::max(seconds, 1e-3)) + " per second";
    });
    c = census(problem.target, problem.parts, problem.layout, problem.robot, &control, threads);
  }
  if (json) {
    nlohmann::json j;
    j["shape"] = problem.target.name;
    j["fixed_solutions"] = c.fixed_solutions;
    j["put_graspable_no_push"] = c.put_graspable_no_push;
    j["put_graspable_with_push"] = c.put_graspable_with_push;
    j["pad_cycle"] = c.pad_cycle;
    j["assemblable"] = c.assemblable;
    // Not RULES.md 8's figures: the stricter reading that the push must settle.
    j["settled_push"] = {{"put_graspable", c.put_graspable_settled_push},
                         {"assemblable", c.assemblable_settled_push}};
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
  std::printf("  where the push must also settle (stricter than RULES.md 4): %llu put-graspable,",
              static_cast<unsigned long long>(c.put_graspable_settled_push));
  for (uint64_t a : c.assemblable_settled_push)
    std::printf(" %llu", static_cast<unsigned long long>(a));
  std::printf(" assemblable\n");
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

}  // namespace somaplan::cli
