// somaplan solve: the general solution finder from the command line.
//
//   somaplan solve --shape cube [--first|--all|--count|--distinct] [--json] [--threads N] [--stats]
//                  [--source-search]
//
// Contract (scripts rely on it): --count prints the number alone on stdout (with --distinct, the
// number of classes); --shape-file takes the JSON or the layered text form; bad input exits 2
// with the message on stderr. Solutions print as lettered layered text, or JSON with --json.
// When stderr is a terminal, a progress line is drawn there while the search runs (and erased).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>

#include "commands.h"
#include "problem_args.h"
#include "progress.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/solve/solver.h"

namespace somaplan::cli {

namespace {

struct SolveOptions {
  ProblemOptions problem;
  bool first = false, all = false, count = false, distinct = false;
  bool json = false, stats = false, source_search = false;
  int threads = SolverOptions{}.threads;
};

nlohmann::json solution_json(const Solution& s, const PartSet& parts) {
  nlohmann::json placed = nlohmann::json::array();
  for (const PlacedPart& p : s.parts) {
    placed.push_back({{"part", parts[p.part].name},
                      {"orientation", p.orientation},
                      {"rotation", p.rotation},
                      {"cells", cells_to_json(p.cells)}});
  }
  return {{"parts", placed}};
}

std::string solution_text(const Solution& s, const std::vector<char>& letters) {
  std::map<char, Cells> by_letter;
  for (const PlacedPart& p : s.parts) by_letter[letters[p.part]] = p.cells;
  return format_lettered_text(by_letter);
}

nlohmann::json stats_json(const SolveStats& st) {
  return {{"nodes", st.nodes},
          {"placements_tried", st.placements_tried},
          {"region_checks", st.region_checks},
          {"region_prunes", st.region_prunes},
          {"dead_cells", st.dead_cells},
          {"dead_parts", st.dead_parts},
          {"sealed_pockets", st.sealed_pockets},
          {"column_subtrees", st.column_subtrees},
          {"part_branches", st.part_branches},
          {"tasks", st.tasks},
          {"simd", st.simd_used},
          {"solutions", st.solutions},
          {"placements", st.placements},
          {"rotations_removed", st.rotations_removed},
          {"sticking_up_orientations", st.sticking_up_orientations},
          {"symmetry_placements_removed", st.symmetry_placements_removed},
          {"symmetries", st.symmetries},
          {"cancelled", st.cancelled},
          {"seconds", st.seconds}};
}

int run_solve(const SolveOptions& o) {
  const Problem problem = load_problem(o.problem);
  const bool all = o.all, count = o.count, distinct = o.distinct, json = o.json;
  const SolveMode mode = count      ? (distinct ? SolveMode::distinct : SolveMode::count)
                         : distinct ? SolveMode::distinct
                         : all      ? SolveMode::all
                                    : SolveMode::first;
  SolverOptions options = o.source_search ? source_search_options() : SolverOptions{};
  options.threads = o.threads;
  const std::vector<char> letters = part_letters(problem.parts);
  nlohmann::json found = nlohmann::json::array();
  std::mutex out_mutex;  // the sink runs on the solver's threads
  SolutionSink sink;
  if (!count) {
    sink = [&](const Solution& s) {
      std::lock_guard<std::mutex> lock(out_mutex);
      if (json) {
        found.push_back(solution_json(s, problem.parts));
      } else {
        std::cout << solution_text(s, letters) << "\n";
      }
      return true;
    };
  }
  SolveControl control;
  SolveStats st;
  {
    // Not over solutions streaming to the same terminal.
    ProgressLine progress(count || json || !isatty(STDOUT_FILENO), [&control](double seconds) {
      const double nodes = static_cast<double>(control.nodes.load());
      const uint64_t total = control.tasks_total.load();
      std::string line = "solving: " + ProgressLine::si(nodes) + " nodes, " +
                         ProgressLine::si(static_cast<double>(control.solutions.load())) +
                         " solutions, " + ProgressLine::si(nodes / std::max(seconds, 1e-3)) +
                         " nodes/s";
      if (total > 1) {
        line += ", " + std::to_string(control.tasks_done.load() * 100 / total) + "% of " +
                std::to_string(total) + " tasks";
      }
      return line;
    });
    st = solve(problem.target, problem.parts, mode, options, &control, sink);
  }
  if (count) {
    std::cout << st.solutions << "\n";
  } else if (json) {
    std::cout << nlohmann::json{{"shape", problem.target.name},
                                {"mode", count      ? "count"
                                         : distinct ? "distinct"
                                         : all      ? "all"
                                                    : "first"},
                                {"solutions", found},
                                {"stats", stats_json(st)}}
                     .dump()
              << "\n";
  }
  if (o.stats) std::cerr << stats_json(st).dump(2) << "\n";
  if (!count && st.solutions == 0) {
    std::cerr << "somaplan solve: no solution\n";
    return 1;
  }
  return 0;
}

}  // namespace

Run solve_command(CLI::App& cmd) {
  auto o = std::make_shared<SolveOptions>();
  add_problem_options(cmd, o->problem);
  CLI::Option* first =
      cmd.add_flag("--first", o->first, "print the first solution found (default)");
  CLI::Option* all = cmd.add_flag("--all", o->all, "print every fixed-position solution");
  first->excludes(all);
  cmd.add_flag("--count", o->count,
               "print the number of solutions alone (with --distinct: of classes)");
  cmd.add_flag("--distinct", o->distinct,
               "one solution per class under the shape's symmetries (mirror parts swap)");
  cmd.add_flag("--json", o->json, "JSON instead of lettered layered text");
  cmd.add_option("--threads", o->threads, "search threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd.add_flag("--stats", o->stats, "the finder's own counters on stderr");
  cmd.add_flag("--source-search", o->source_search,
               "the source's search (the solver before issue 13), for comparison");
  return [o] { return run_solve(*o); };
}

}  // namespace somaplan::cli
