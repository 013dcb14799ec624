#include "somaplan/api/job_request.h"

#include <set>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::api {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& code, const std::string& where,
                       const std::string& message) {
  throw InputError(code, where, message);
}

// The planner's parsers name places inside the value they were given; the request names the
// value itself. "cells[3][1]" inside "shape" is "shape.cells[3][1]"; "[2]" is "shape[2]"; a
// text position "line 3, column 5" becomes "shape_text line 3, column 5".
[[noreturn]] void rethrow_under(const InputError& e, const std::string& prefix, char sep = '.') {
  std::string message = e.what();
  if (!e.where().empty() && message.rfind(e.where() + ": ", 0) == 0)
    message = message.substr(e.where().size() + 2);
  std::string where = prefix;
  if (!e.where().empty()) {
    if (e.where()[0] == '[')
      where += e.where();
    else if (e.where().rfind(prefix, 0) == 0)
      where = e.where();  // already names the value
    else
      where += std::string(1, sep) + e.where();
  }
  throw InputError(e.code(), where, message);
}

void expect_only(const json& j, const std::string& where, const std::set<std::string>& keys) {
  for (const auto& [key, value] : j.items())
    if (!keys.count(key))
      fail("unknown_key", where.empty() ? key : where + "." + key, "unknown key \"" + key + "\"");
}

double positive_number(const json& j, const std::string& where, double max) {
  if (!j.is_number())
    fail("wrong_type", where, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!(v > 0) || v > max)
    fail("out_of_range", where,
         "must be > 0 and at most " + std::to_string(static_cast<long>(max)));
  return v;
}

int64_t integer_in(const json& j, const std::string& where, int64_t lo, int64_t hi) {
  if (!j.is_number_integer())
    fail("wrong_type", where, std::string("expected an integer, got ") + j.type_name());
  // nlohmann stores every non-negative integer as unsigned (and those beyond int64 only so):
  // compare each kind in its own type.
  const bool in_range = j.is_number_unsigned() ? j.get<uint64_t>() <= uint64_t(hi) &&
                                                     (lo <= 0 || j.get<uint64_t>() >= uint64_t(lo))
                                               : j.get<int64_t>() >= lo && j.get<int64_t>() <= hi;
  if (!in_range)
    fail("out_of_range", where,
         "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return j.get<int64_t>();
}

void apply_options(const json& o, api::JobSpec& spec) {
  if (!o.is_object())
    fail("wrong_type", "options", std::string("expected an object, got ") + o.type_name());
  expect_only(o, "options",
              {"best_k", "solution_budget_s", "deadline_s", "boredom", "max_solutions"});
  if (o.contains("best_k"))
    spec.options.best_k = static_cast<int>(integer_in(o["best_k"], "options.best_k", 1, kMaxBestK));
  if (o.contains("solution_budget_s"))
    spec.robot.solution_budget_s =
        positive_number(o["solution_budget_s"], "options.solution_budget_s", 3600);
  if (o.contains("deadline_s"))
    spec.robot.job_deadline_s = positive_number(o["deadline_s"], "options.deadline_s", 86400);
  if (o.contains("boredom")) {
    if (!o["boredom"].is_boolean()) fail("wrong_type", "options.boredom", "expected true or false");
    spec.options.boredom = o["boredom"].get<bool>();
  }
  if (o.contains("max_solutions"))
    spec.options.max_solutions = static_cast<uint64_t>(
        integer_in(o["max_solutions"], "options.max_solutions", 0, int64_t(1) << 40));
}

}  // namespace

void check_json_depth(std::string_view text, int max_depth) {
  int depth = 0, line = 1, column = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    ++column;
    if (c == '\n') ++line, column = 0;
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        fail("too_deep", "line " + std::to_string(line) + ", column " + std::to_string(column),
             "JSON nested deeper than " + std::to_string(max_depth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

api::JobSpec parse_job_request(std::string_view body) {
  check_json_depth(body);
  // parse_json_text: size limit, syntax errors as "line L, column C", duplicate keys refused.
  const json j = json::parse(parse_json_text(body).dump());
  if (!j.is_object())
    fail("wrong_type", "", std::string("the request must be a JSON object, got ") + j.type_name());
  expect_only(j, "",
              {"shape", "shape_text", "figure", "name", "parts", "layout", "robot", "options"});

  api::JobSpec spec;
  const int given =
      int(j.contains("shape")) + int(j.contains("shape_text")) + int(j.contains("figure"));
  if (given != 1)
    fail(given == 0 ? "missing_shape" : "ambiguous_shape", "",
         "give exactly one of \"shape\", \"shape_text\" or \"figure\"");

  std::string default_puzzle = "soma";
  if (j.contains("shape")) {
    try {
      spec.shape = parse_shape_json(j["shape"].dump());
    } catch (const InputError& e) {
      rethrow_under(e, "shape");
    }
  } else if (j.contains("shape_text")) {
    if (!j["shape_text"].is_string())
      fail("wrong_type", "shape_text", "expected a string of layered text");
    try {
      spec.shape = parse_shape_text(j["shape_text"].get<std::string>());
    } catch (const InputError& e) {
      rethrow_under(e, "shape_text", ' ');
    }
  } else {
    if (!j["figure"].is_string()) fail("wrong_type", "figure", "expected a figure name");
    const std::string name = j["figure"].get<std::string>();
    const Figure* f = find_figure(name);
    if (!f) fail("unknown_figure", "figure", "no figure named \"" + name + "\" in the library");
    spec.shape = f->shape;
    if (spec.shape.name.empty()) spec.shape.name = f->name;
    default_puzzle = f->puzzle;
  }
  if (j.contains("name")) {
    if (!j["name"].is_string()) fail("wrong_type", "name", "expected a string");
    spec.shape.name = j["name"].get<std::string>();
  }
  // A plan names its target (plan_from_json requires the name, shape_to_json omits an empty
  // one): an unnamed shape is called "shape" so that its plans read back.
  if (spec.shape.name.empty()) spec.shape.name = "shape";

  if (j.contains("parts")) {
    // Any part-set form (docs/input-formats.md), or the name -> cells map on its own
    // ({"vee": [[0,0,0], ...], ...}): inside a job, "parts" already says what it is.
    nlohmann::json parts = j["parts"];
    if (parts.is_object() && !parts.contains("parts") && !parts.contains("puzzle"))
      parts = nlohmann::json{{"parts", std::move(parts)}};
    try {
      spec.parts = parse_parts_json(parts.dump());
    } catch (const InputError& e) {
      rethrow_under(e, "parts");
    }
  } else {
    const Puzzle* p = find_puzzle(default_puzzle);
    spec.parts = p ? p->parts : soma_parts();
  }

  if (j.contains("robot")) spec.robot = robot_from_json(j["robot"], "robot");
  if (j.contains("options")) apply_options(j["options"], spec);

  validate(spec.shape, spec.parts, kDefaultMaxCells);
  // "layout": "advise" asks the engine for presentation advice (advise.h); the default layout
  // is where the advice starts.
  spec.advise = j.contains("layout") && j["layout"].is_string();
  if (spec.advise && j["layout"].get<std::string>() != "advise")
    fail("bad_layout", "layout",
         "expected a layout (an array of presentations) or the string \"advise\", got \"" +
             j["layout"].get<std::string>() + "\"");
  spec.layout = j.contains("layout") && !spec.advise ? layout_from_json(j["layout"], "layout")
                                                     : default_layout(spec.parts);
  validate_layout(spec.layout, spec.parts);
  return spec;
}

}  // namespace somaplan::api
