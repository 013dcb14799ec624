// The options of `somaplan plan`, `census` and `advise` beyond the problem (problem_args.h):
// --layout F (layout JSON, plan_json.h) and --robot F (robot JSON); either may be '-' for
// standard input. The layout defaults to default_layout. Every error is an InputError naming the
// option or the JSON path.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "commands.h"
#include "problem_args.h"
#include "somaplan/core/errors.h"
#include "somaplan/geometry/robot.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::cli {

struct AssemblyOptions {
  ProblemOptions problem;
  std::string layout_file, robot_file;
};

struct AssemblyProblem {
  Shape target;
  PartSet parts;
  Layout layout;
  RobotSettings robot;
};

inline nlohmann::json parse_json_file(const std::string& path, const std::string& option) {
  std::string text = read_text_file(path, option);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("bad_json", option + " " + path, e.what());
  }
}

// with_layout false for advise, which searches the layouts itself.
inline void add_assembly_options(CLI::App& cmd, AssemblyOptions& o, bool with_layout = true) {
  add_problem_options(cmd, o.problem);
  if (with_layout)
    cmd.add_option("--layout", o.layout_file, "the parts' presentations, layout JSON");
  cmd.add_option("--robot", o.robot_file, "robot settings JSON (default: RULES.md's)");
}

inline AssemblyProblem load_assembly_problem(const AssemblyOptions& o) {
  const std::vector<std::string> files = {o.problem.shape_file, o.problem.parts_file, o.layout_file,
                                          o.robot_file};
  if (std::count(files.begin(), files.end(), "-") > 1)
    throw InputError("usage", "", "only one file can be standard input ('-')");
  Problem problem = load_problem(o.problem);
  AssemblyProblem out;
  out.target = std::move(problem.target);
  out.parts = std::move(problem.parts);
  if (!o.robot_file.empty()) out.robot = robot_from_json(parse_json_file(o.robot_file, "--robot"));
  out.layout = o.layout_file.empty() ? default_layout(out.parts)
                                     : layout_from_json(parse_json_file(o.layout_file, "--layout"));
  validate_layout(out.layout, out.parts);
  return out;
}

}  // namespace somaplan::cli
