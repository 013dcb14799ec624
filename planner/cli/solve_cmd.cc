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
#include <mutex>

#include "commands.h"
#include "problem_args.h"
#include "progress.h"
#include "somaplan/core/errors.h"
#include "somaplan/core/options.h"
#include "somaplan/input/io.h"
#include "somaplan/solve/solver.h"

namespace somaplan::cli {

namespace {

constexpr const char* kUsage =
    "usage: somaplan solve (--shape NAME | --shape-file F) [--parts NAME | --parts-file F]\n"
    "                      [--first | --all | --count | --distinct] [--json] [--threads N]\n"
    "                      [--stats] [--source-search]\n"
    "  --first     print the first solution found (default)\n"
    "  --all       print every fixed-position solution\n"
    "  --count     print the number of solutions alone (with --distinct: of classes)\n"
    "  --distinct  one solution per class under the shape's symmetries (mirror parts swap)\n"
    "  --json      JSON instead of lettered layered text\n"
    "  --stats     the finder's own counters on stderr\n"
    "  --source-search  the source's search (the solver before issue 13), for comparison\n";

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

}  // namespace

int solve_command(const Args& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  Problem problem;
  const std::vector<std::string> rest = parse_problem(args, &problem);
  bool all = false, count = false, distinct = false, json = false, stats = false;
  bool source_search = false;
  int threads = SolverOptions{}.threads;
  for (size_t i = 0; i < rest.size(); ++i) {
    const std::string& a = rest[i];
    if (a == "--first") {
      all = false;
    } else if (a == "--all") {
      all = true;
    } else if (a == "--count") {
      count = true;
    } else if (a == "--distinct") {
      distinct = true;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--stats") {
      stats = true;
    } else if (a == "--source-search") {
      source_search = true;
    } else if (a == "--threads" && i + 1 < rest.size()) {
      threads = static_cast<int>(parse_integer_option(a, rest[++i], 1, 256));
    } else {
      std::fputs(kUsage, stderr);
      throw InputError("usage", a, "unknown option for solve");
    }
  }
  const SolveMode mode = count      ? (distinct ? SolveMode::distinct : SolveMode::count)
                         : distinct ? SolveMode::distinct
                         : all      ? SolveMode::all
                                    : SolveMode::first;
  SolverOptions options = source_search ? source_search_options() : SolverOptions{};
  options.threads = threads;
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
  if (stats) std::cerr << stats_json(st).dump(2) << "\n";
  if (!count && st.solutions == 0) {
    std::cerr << "somaplan solve: no solution\n";
    return 1;
  }
  return 0;
}

}  // namespace somaplan::cli
