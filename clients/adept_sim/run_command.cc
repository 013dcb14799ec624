#include "adept_sim/run_command.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "adept_sim/val2/program.h"
#include "adept_sim/world/run.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::adept_sim {

namespace {

struct RunCommandOptions {
  std::string module_path, expect_path, locations_path, layout_path, gripper_path;
  std::string puzzle_name = "soma", main_name = "plan";
  int perturb = 0;
  uint64_t seed = 1;
  bool json = false;
};

// Every option of `adept-sim run`, declared once (CLI11 writes the help).
void declare_options(CLI::App& app, RunCommandOptions& o) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("adept-sim run: ") + e.what() + " (see --help)\n";
  });
  app.add_option("MODULE.v2", o.module_path, "the module (- for standard input)")->required();
  app.add_option("--expect", o.expect_path,
                 "the built figure must equal this shape (layered text or JSON) up to translation");
  app.add_option("--locations", o.locations_path,
                 "taught locations and tables (docs/val2.md, \"The work cell\"; default layout)");
  app.add_option("--layout", o.layout_path,
                 "the parts' presentations, JSON (default: RULES.md's default layout)");
  app.add_option("--gripper", o.gripper_path,
                 "the gripper's geometry (docs/val2.md, \"The work cell\")");
  app.add_option("--puzzle", o.puzzle_name, "the parts on the bench (a shipped puzzle)")
      ->capture_default_str();
  app.add_option("--main", o.main_name, "the program to run")->capture_default_str();
  app.add_option("--perturb", o.perturb,
                 "run N times, each presented part displaced up to half a cubit in x and y")
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "the displacements' seed")
      ->capture_default_str()
      ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 40));
  app.add_flag("--json", o.json,
               "print the result and the trace as JSON (docs/val2.md, \"The trace\")");
  app.footer(
      "exit: 0 every run without fault (and the expected shape), 1 a fault or a difference, 2\n"
      "unreadable or bad usage");
}

struct Unreadable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole file, or standard input for "-".
std::string slurp(const std::string& path) {
  if (path == "-") {
    std::stringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Unreadable(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json cells_json(const Cells& cells) {
  nlohmann::json out = nlohmann::json::array();
  for (const Cell& c : cells) out.push_back({c.x, c.y, c.z});
  return out;
}

}  // namespace

int run_command(int argc, char** argv) {
  CLI::App app(
      "Executes the module's main program on the simulated work cell: every motion swept and\n"
      "checked for collision, grips, releases, falls, pushes; then each part's pose against the\n"
      "cells the program builds (docs/val2.md, \"What adept-sim executes\").",
      "adept-sim run");
  RunCommandOptions opts;
  declare_options(app, opts);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help exits 0
  }
  const std::string& module_path = opts.module_path;
  const std::string& expect_path = opts.expect_path;
  const std::string& locations_path = opts.locations_path;
  const std::string& layout_path = opts.layout_path;
  const std::string& gripper_path = opts.gripper_path;
  const std::string& puzzle_name = opts.puzzle_name;
  const std::string& main_name = opts.main_name;
  const int perturb = opts.perturb;
  const uint64_t seed = opts.seed;
  const bool json = opts.json;

  // Everything the run needs, read before anything moves: a file that cannot be read is exit 2.
  std::string text;
  std::vector<val2::Program> programs;
  Plan plan;
  sim::RunOptions options;
  Cells expected;
  try {
    text = slurp(module_path);
    const Puzzle* puzzle = find_puzzle(puzzle_name);
    if (!puzzle) throw Unreadable("--puzzle: no shipped puzzle named '" + puzzle_name + "'");
    const Layout layout = layout_path.empty()
                              ? default_layout(puzzle->parts)
                              : layout_from_json(nlohmann::json::parse(slurp(layout_path)));
    validate_layout(layout, puzzle->parts);
    if (!expect_path.empty()) expected = parse_shape(slurp(expect_path), expect_path).cells;
    if (!locations_path.empty()) {
      options.locations_text = slurp(locations_path);
      options.locations_file = locations_path;
    }
    if (!gripper_path.empty()) {
      options.gripper_text = slurp(gripper_path);
      options.gripper_file = gripper_path;
    }
    options.main = main_name;
    options.trace = json;
    try {
      programs = val2::parse_programs(text);
    } catch (const InputError& e) {
      throw Unreadable(module_path + ": " + e.what());
    }
    plan = sim::plan_of_module(text, main_name, puzzle->parts, layout, RobotSettings{});
  } catch (const Unreadable& e) {
    std::fprintf(stderr, "adept-sim: %s\n", e.what());
    return 2;
  } catch (const val2::ProgramError& e) {
    std::fprintf(stderr, "adept-sim: %s: %s\n", module_path.c_str(), e.what());
    return 1;
  } catch (const InputError& e) {
    // The module reads but its main program does not describe a plan this cell can set up, or a
    // side file is malformed.
    const bool module_error = e.code().rfind("val2_", 0) == 0;
    std::fprintf(stderr, "adept-sim: %s: %s\n", module_error ? module_path.c_str() : "input",
                 e.what());
    return module_error && e.code() != "val2_syntax" ? 1 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adept-sim: %s\n", e.what());
    return 2;
  }

  const int runs = perturb > 0 ? perturb : 1;
  int succeeded = 0;
  std::string first_fault;
  sim::RunResult first;
  nlohmann::json results = nlohmann::json::array();
  for (int k = 0; k < runs; ++k) {
    sim::RunOptions o = options;
    o.trace = json && k == 0;
    if (perturb > 0) o.displacements = sim::envelope_displacements(plan.steps.size(), seed + k);
    sim::RunResult r;
    try {
      r = sim::run_module(programs, plan, o);
    } catch (const InputError& e) {
      std::fprintf(stderr, "adept-sim: %s\n", e.what());
      return 2;
    }
    if (r.ok && !expected.empty() && normalize(r.built) != normalize(expected)) {
      r.ok = false;
      r.fault = "the built figure is not " + expect_path + ": built\n" +
                format_shape_text(r.built) + "expected\n" + format_shape_text(expected);
    }
    if (r.ok)
      ++succeeded;
    else if (first_fault.empty())
      first_fault = (perturb > 0 ? "run " + std::to_string(k + 1) + " (seed " +
                                       std::to_string(seed + k) + "): "
                                 : "") +
                    r.fault;
    nlohmann::json entry = {{"ok", r.ok}, {"motions", r.motions}, {"built", cells_json(r.built)}};
    if (!r.ok) entry["fault"] = r.fault;
    if (perturb > 0) {
      entry["seed"] = seed + k;
      nlohmann::json d = nlohmann::json::array();
      for (const auto& v : o.displacements) d.push_back({v.x(), v.y()});
      entry["displacements_cubits"] = d;
    }
    results.push_back(entry);
    if (k == 0) first = std::move(r);
  }

  if (json) {
    nlohmann::json out = {{"ok", succeeded == runs},
                          {"runs", runs},
                          {"succeeded", succeeded},
                          {"results", results},
                          {"trace", first.trace}};
    std::cout << out.dump(1) << "\n";
  } else {
    for (const std::string& line : sim::report_lines(first)) std::cout << line << "\n";
    if (perturb > 0)
      std::cout << "Perturbed runs: " << succeeded << " of " << runs << " built the figure\n";
  }
  if (succeeded != runs) {
    std::fprintf(stderr, "adept-sim: %s\n", first_fault.c_str());
    return 1;
  }
  return 0;
}

}  // namespace somaplan::adept_sim
