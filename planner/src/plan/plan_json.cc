// The JSON form of plans (docs/plan-format.md). Readers are strict: every object's keys are
// checked against the documented list before any value is read, so a typo is reported as an
// unknown key rather than silently ignored.
#include "somaplan/plan/plan_json.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string_view>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"

namespace somaplan {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const char* code, const std::string& where, const std::string& message) {
  throw InputError(code, where, message);
}

std::string key_path(const std::string& where, std::string_view key) {
  return where.empty() ? std::string(key) : where + "." + std::string(key);
}

std::string index_path(const std::string& where, size_t i) {
  return where + "[" + std::to_string(i) + "]";
}

// j must be an object whose keys are all in `allowed`.
void expect_object(const json& j, const std::string& where,
                   std::initializer_list<std::string_view> allowed) {
  if (!j.is_object())
    fail("wrong_type", where, std::string("expected an object, got ") + j.type_name());
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    if (!known) fail("unknown_key", key_path(where, key), "unknown key '" + key + "'");
  }
}

const json& member(const json& j, const std::string& where, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) fail("missing_key", key_path(where, key), "missing key");
  return *it;
}

void expect_array(const json& j, const std::string& where) {
  if (!j.is_array())
    fail("wrong_type", where, std::string("expected an array, got ") + j.type_name());
}

int64_t integer_value(const json& j, const std::string& where, int64_t lo, int64_t hi) {
  if (j.is_number_float()) fail("not_integer", where, "expected an integer, got " + j.dump());
  if (!j.is_number_integer())
    fail("wrong_type", where, std::string("expected an integer, got ") + j.type_name());
  if (j.is_number_unsigned() && j.get<uint64_t>() > static_cast<uint64_t>(hi))
    fail("out_of_range", where, "integer out of range");
  const int64_t v = j.get<int64_t>();
  if (v < lo || v > hi)
    fail("out_of_range", where,
         "integer " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
  return v;
}

double number_value(const json& j, const std::string& where) {
  if (!j.is_number())
    fail("wrong_type", where, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail("out_of_range", where, "number is not finite");
  return v;
}

bool bool_value(const json& j, const std::string& where) {
  if (!j.is_boolean())
    fail("wrong_type", where, std::string("expected true or false, got ") + j.type_name());
  return j.get<bool>();
}

std::string string_value(const json& j, const std::string& where) {
  if (!j.is_string())
    fail("wrong_type", where, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

std::string name_value(const json& j, const std::string& where) {
  std::string s = string_value(j, where);
  if (s.empty()) fail("bad_value", where, "empty name");
  return s;
}

json cell_to_json(Cell c) {
  return json::array({c.x, c.y, c.z});
}

Cell cell_from_json(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3)
    fail("wrong_type", where, "expected a cell [x, y, z] of three integers");
  int v[3];
  for (size_t i = 0; i < 3; ++i)
    v[i] = static_cast<int>(
        integer_value(j[i], index_path(where, i), -kMaxCoordinate, kMaxCoordinate));
  return {v[0], v[1], v[2]};
}

FingerAxis axis_from_json(const json& j, const std::string& where) {
  const std::string s = string_value(j, where);
  if (s == "x") return FingerAxis::x;
  if (s == "y") return FingerAxis::y;
  fail("bad_value", where, "finger axis must be \"x\" or \"y\", got \"" + s + "\"");
}

int tilt_from_json(const json& j, const std::string& where) {
  const int64_t v =
      integer_value(j, where, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  if (v != -90 && v != 0 && v != 90)
    fail("bad_value", where, "tilt must be -90, 0 or 90, got " + std::to_string(v));
  return static_cast<int>(v);
}

json manipulation_to_json(const Manipulation& m) {
  return json{{"put_tilt", m.put_tilt},
              {"table", cells_to_json(m.table)},
              {"put_grasp", grasp_to_json(m.put_grasp)},
              {"get_tilt", m.get_tilt},
              {"get_grasp", grasp_to_json(m.get_grasp)}};
}

Manipulation manipulation_from_json(const json& j, const std::string& where) {
  expect_object(j, where, {"put_tilt", "table", "put_grasp", "get_tilt", "get_grasp"});
  Manipulation m;
  m.put_tilt = tilt_from_json(member(j, where, "put_tilt"), key_path(where, "put_tilt"));
  m.table = cells_from_json(member(j, where, "table"), key_path(where, "table"));
  m.put_grasp = grasp_from_json(member(j, where, "put_grasp"), key_path(where, "put_grasp"));
  m.get_tilt = tilt_from_json(member(j, where, "get_tilt"), key_path(where, "get_tilt"));
  m.get_grasp = grasp_from_json(member(j, where, "get_grasp"), key_path(where, "get_grasp"));
  return m;
}

json push_to_json(const std::optional<Push>& p) {
  if (!p) return nullptr;
  return json{{"axis", to_string(p->axis)},
              {"direction", p->direction},
              {"displaced", cells_to_json(p->displaced)}};
}

std::optional<Push> push_from_json(const json& j, const std::string& where) {
  if (j.is_null()) return std::nullopt;
  expect_object(j, where, {"axis", "direction", "displaced"});
  Push p;
  p.axis = axis_from_json(member(j, where, "axis"), key_path(where, "axis"));
  const std::string dir_where = key_path(where, "direction");
  const json& dir = member(j, where, "direction");
  if (!dir.is_number_integer() || (dir.get<int64_t>() != 1 && dir.get<int64_t>() != -1))
    fail("bad_value", dir_where, "push direction must be 1 or -1");
  p.direction = dir.get<int>();
  p.displaced = cells_from_json(member(j, where, "displaced"), key_path(where, "displaced"));
  return p;
}

json step_to_json(const Step& s) {
  json manipulations = json::array();
  for (const Manipulation& m : s.manipulations) manipulations.push_back(manipulation_to_json(m));
  return json{{"part", s.part},
              {"location", s.location},
              {"presented", cells_to_json(s.presented)},
              {"acquisition", s.acquisition == Acquisition::get ? "get" : "pick"},
              {"acquire_grasp", grasp_to_json(s.acquire_grasp)},
              {"manipulations", std::move(manipulations)},
              {"final", cells_to_json(s.final_cells)},
              {"put_grasp", grasp_to_json(s.put_grasp)},
              {"push", push_to_json(s.push)},
              {"pad", json::array({s.pad_x, s.pad_y})}};
}

Step step_from_json(const json& j, const std::string& where) {
  expect_object(j, where,
                {"part", "location", "presented", "acquisition", "acquire_grasp", "manipulations",
                 "final", "put_grasp", "push", "pad"});
  Step s;
  s.part = name_value(member(j, where, "part"), key_path(where, "part"));
  s.location = name_value(member(j, where, "location"), key_path(where, "location"));
  s.presented = cells_from_json(member(j, where, "presented"), key_path(where, "presented"));
  const std::string acq_where = key_path(where, "acquisition");
  const std::string acq = string_value(member(j, where, "acquisition"), acq_where);
  if (acq == "get")
    s.acquisition = Acquisition::get;
  else if (acq == "pick")
    s.acquisition = Acquisition::pick;
  else
    fail("bad_value", acq_where, "acquisition must be \"get\" or \"pick\", got \"" + acq + "\"");
  s.acquire_grasp =
      grasp_from_json(member(j, where, "acquire_grasp"), key_path(where, "acquire_grasp"));
  const std::string man_where = key_path(where, "manipulations");
  const json& man = member(j, where, "manipulations");
  expect_array(man, man_where);
  for (size_t i = 0; i < man.size(); ++i)
    s.manipulations.push_back(manipulation_from_json(man[i], index_path(man_where, i)));
  s.final_cells = cells_from_json(member(j, where, "final"), key_path(where, "final"));
  s.put_grasp = grasp_from_json(member(j, where, "put_grasp"), key_path(where, "put_grasp"));
  if (auto it = j.find("push"); it != j.end())
    s.push = push_from_json(*it, key_path(where, "push"));
  const std::string pad_where = key_path(where, "pad");
  const json& pad = member(j, where, "pad");
  if (!pad.is_array() || pad.size() != 2)
    fail("wrong_type", pad_where, "expected pad offsets [x, y] of two integers");
  s.pad_x = static_cast<int>(integer_value(pad[0], index_path(pad_where, 0), 0, kMaxCoordinate));
  s.pad_y = static_cast<int>(integer_value(pad[1], index_path(pad_where, 1), 0, kMaxCoordinate));
  return s;
}

json stats_to_json(const PlanStats& s) {
  return json{{"manipulations", s.manipulations},
              {"pushes", s.pushes},
              {"solution_index", s.solution_index}};
}

PlanStats stats_from_json(const json& j, const std::string& where) {
  expect_object(j, where, {"manipulations", "pushes", "solution_index"});
  PlanStats s;
  if (auto it = j.find("manipulations"); it != j.end())
    s.manipulations = static_cast<int>(
        integer_value(*it, key_path(where, "manipulations"), 0, std::numeric_limits<int>::max()));
  if (auto it = j.find("pushes"); it != j.end())
    s.pushes = static_cast<int>(
        integer_value(*it, key_path(where, "pushes"), 0, std::numeric_limits<int>::max()));
  if (auto it = j.find("solution_index"); it != j.end()) {
    const std::string w = key_path(where, "solution_index");
    if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<int64_t>() >= 0))
      fail("wrong_type", w, "expected a non-negative integer");
    s.solution_index = it->get<uint64_t>();
  }
  return s;
}

// RobotSettings fields by kind, with their JSON names: the one list readers and writers share.
struct DoubleField {
  const char* name;
  double RobotSettings::*field;
  double min;
  bool min_exclusive;
};
constexpr DoubleField kDoubleFields[] = {
    {"cubit_mm", &RobotSettings::cubit_mm, 0, true},
    {"pad_cubits", &RobotSettings::pad_cubits, 0, false},
    {"grip_depth_cubits", &RobotSettings::grip_depth_cubits, 0, true},
    {"finger_spring_cubits", &RobotSettings::finger_spring_cubits, 0, false},
    {"drop_cubits", &RobotSettings::drop_cubits, 0, false},
    {"solution_budget_s", &RobotSettings::solution_budget_s, 0, true},
    {"job_deadline_s", &RobotSettings::job_deadline_s, 0, true},
};
struct IntField {
  const char* name;
  int RobotSettings::*field;
  int min, max;
};
constexpr IntField kIntFields[] = {
    {"max_manipulations", &RobotSettings::max_manipulations, 0, 16},
    {"wrist_roll_min_deg", &RobotSettings::wrist_roll_min_deg, -3600, 3600},
    {"wrist_roll_max_deg", &RobotSettings::wrist_roll_max_deg, -3600, 3600},
};
struct BoolField {
  const char* name;
  bool RobotSettings::*field;
};
constexpr BoolField kBoolFields[] = {
    {"allow_last_push", &RobotSettings::allow_last_push},
    {"allow_tilt", &RobotSettings::allow_tilt},
};

}  // namespace

const char* to_string(FingerAxis a) {
  return a == FingerAxis::x ? "x" : "y";
}

json grasp_to_json(const Grasp& g) {
  return json{{"cubie", cell_to_json(g.cubie)}, {"axis", to_string(g.axis)}};
}

Grasp grasp_from_json(const json& j, const std::string& where) {
  expect_object(j, where, {"cubie", "axis"});
  Grasp g;
  g.cubie = cell_from_json(member(j, where, "cubie"), key_path(where, "cubie"));
  g.axis = axis_from_json(member(j, where, "axis"), key_path(where, "axis"));
  return g;
}

json robot_to_json(const RobotSettings& robot) {
  json j = json::object();
  for (const DoubleField& f : kDoubleFields) j[f.name] = robot.*f.field;
  for (const IntField& f : kIntFields) j[f.name] = robot.*f.field;
  for (const BoolField& f : kBoolFields) j[f.name] = robot.*f.field;
  return j;
}

RobotSettings robot_from_json(const json& j, const std::string& where) {
  if (!j.is_object())
    fail("wrong_type", where, std::string("expected an object, got ") + j.type_name());
  RobotSettings robot;
  for (const auto& [key, value] : j.items()) {
    const std::string w = key_path(where, key);
    bool known = false;
    for (const DoubleField& f : kDoubleFields) {
      if (key != f.name) continue;
      known = true;
      const double v = number_value(value, w);
      if (f.min_exclusive ? v <= f.min : v < f.min)
        fail("out_of_range", w, std::string("must be ") + (f.min_exclusive ? "> " : ">= ") + "0");
      robot.*f.field = v;
    }
    for (const IntField& f : kIntFields) {
      if (key != f.name) continue;
      known = true;
      robot.*f.field = static_cast<int>(integer_value(value, w, f.min, f.max));
    }
    for (const BoolField& f : kBoolFields) {
      if (key != f.name) continue;
      known = true;
      robot.*f.field = bool_value(value, w);
    }
    if (!known) fail("unknown_key", w, "unknown robot setting '" + key + "'");
  }
  if (robot.wrist_roll_min_deg > robot.wrist_roll_max_deg)
    fail("out_of_range", key_path(where, "wrist_roll_min_deg"),
         "wrist_roll_min_deg exceeds wrist_roll_max_deg");
  return robot;
}

json layout_to_json(const Layout& layout) {
  json a = json::array();
  for (const Presentation& p : layout)
    a.push_back(
        json{{"part", p.part}, {"location", p.location}, {"cells", cells_to_json(p.cells)}});
  return a;
}

Layout layout_from_json(const json& j, const std::string& where) {
  expect_array(j, where);
  Layout layout;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string w = index_path(where, i);
    expect_object(j[i], w, {"part", "location", "cells"});
    Presentation p;
    p.part = name_value(member(j[i], w, "part"), key_path(w, "part"));
    p.location = name_value(member(j[i], w, "location"), key_path(w, "location"));
    p.cells = cells_from_json(member(j[i], w, "cells"), key_path(w, "cells"));
    layout.push_back(std::move(p));
  }
  return layout;
}

const char* to_string(Origin o) {
  switch (o) {
    case Origin::defaults:
      return "defaults";
    case Origin::job:
      return "job";
    case Origin::advice:
      return "advice";
  }
  return "?";
}

namespace {

Origin origin_from_json(const json& j, const std::string& where, bool advice_allowed) {
  const std::string v = string_value(j, where);
  if (v == "defaults") return Origin::defaults;
  if (v == "job") return Origin::job;
  if (v == "advice" && advice_allowed) return Origin::advice;
  fail("bad_origin", where,
       std::string("expected \"defaults\", \"job\"") + (advice_allowed ? " or \"advice\"" : "") +
           ", got \"" + v + "\"");
}

}  // namespace

json plan_to_json(const Plan& plan) {
  json steps = json::array();
  for (const Step& s : plan.steps) steps.push_back(step_to_json(s));
  return json{{"format", kPlanFormat},
              {"target", shape_to_json(plan.target)},
              {"parts", parts_to_json(plan.parts)},
              {"robot", robot_to_json(plan.robot)},
              {"centre", cell_to_json(plan.centre)},
              {"steps", std::move(steps)},
              {"origin",
               {{"presentations", to_string(plan.origin.presentations)},
                {"robot", to_string(plan.origin.robot)}}},
              {"stats", stats_to_json(plan.stats)}};
}

Plan plan_from_json(const json& j) {
  const std::string root;
  expect_object(j, root,
                {"format", "target", "parts", "robot", "centre", "steps", "origin", "stats"});
  const json& format = member(j, root, "format");
  if (!format.is_string() || format.get<std::string>() != kPlanFormat)
    fail("bad_format", "format", std::string("expected \"") + kPlanFormat + "\"");

  Plan plan;
  const json& target = member(j, root, "target");
  expect_object(target, "target", {"name", "cells"});
  // The name is optional, as shape_to_json (io.h) leaves an empty one out.
  if (target.contains("name"))
    plan.target.name = string_value(target.at("name"), "target.name");
  plan.target.cells = cells_from_json(member(target, "target", "cells"), "target.cells");

  const json& parts = member(j, root, "parts");
  expect_array(parts, "parts");
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string w = index_path("parts", i);
    expect_object(parts[i], w, {"name", "cells"});
    Part p;
    p.name = name_value(member(parts[i], w, "name"), key_path(w, "name"));
    p.cells = cells_from_json(member(parts[i], w, "cells"), key_path(w, "cells"));
    plan.parts.push_back(std::move(p));
  }

  plan.robot = robot_from_json(member(j, root, "robot"), "robot");
  plan.centre = cell_from_json(member(j, root, "centre"), "centre");

  const json& steps = member(j, root, "steps");
  expect_array(steps, "steps");
  for (size_t i = 0; i < steps.size(); ++i)
    plan.steps.push_back(step_from_json(steps[i], index_path("steps", i)));

  // RULES.md 9. Optional for plans written before it existed: absent, the plan claims nothing.
  if (auto it = j.find("origin"); it != j.end()) {
    expect_object(*it, "origin", {"presentations", "robot"});
    plan.origin.presentations =
        origin_from_json(member(*it, "origin", "presentations"), "origin.presentations", true);
    plan.origin.robot = origin_from_json(member(*it, "origin", "robot"), "origin.robot", false);
  }
  if (auto it = j.find("stats"); it != j.end()) plan.stats = stats_from_json(*it, "stats");
  return plan;
}

}  // namespace somaplan
