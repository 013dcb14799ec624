// The options of `somaplan plan` and `somaplan census` beyond the problem (problem_args.h):
// --layout F (layout JSON, plan_json.h) and --robot F (robot JSON). The layout defaults to
// default_layout. Every error is an InputError naming the option or the JSON path.
#pragma once

#include <string>
#include <vector>

#include "commands.h"
#include "problem_args.h"
#include "somaplan/core/errors.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/geometry/robot.h"

namespace somaplan::cli {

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

// Consumes the problem, layout and robot options; returns the rest in order.
inline std::vector<std::string> parse_assembly_problem(const Args& args, AssemblyProblem* out) {
  std::vector<std::string> mine, rest;
  std::string layout_file, robot_file;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--layout" || a == "--robot") {
      if (i + 1 >= args.size()) throw InputError("usage", a, "option " + a + " needs a value");
      (a == "--layout" ? layout_file : robot_file) = args[++i];
    } else {
      mine.push_back(a);
    }
  }
  Problem problem;
  rest = parse_problem(mine, &problem);
  out->target = std::move(problem.target);
  out->parts = std::move(problem.parts);
  if (!robot_file.empty()) out->robot = robot_from_json(parse_json_file(robot_file, "--robot"));
  out->layout = layout_file.empty() ? default_layout(out->parts)
                                    : layout_from_json(parse_json_file(layout_file, "--layout"));
  validate_layout(out->layout, out->parts);
  return rest;
}

}  // namespace somaplan::cli
