// The JSON form of plans, robot settings and layouts (docs/plan-format.md is the reference).
//
// Writers produce exactly the documented form; readers accept exactly that form and nothing
// else. Every reader throws somaplan::InputError whose where() is the JSON path of the first
// malformed field ("steps[3].manipulations[0].put_tilt", "robot.cubit_mm", ...): a missing key,
// a value of the wrong type, an unknown key, an axis other than "x"/"y", a tilt other than
// -90/0/90, a non-integer or out-of-range cell coordinate, an empty cell list.
//
// Readers check form, not rules: a plan that parses may still break RULES.md; check_plan
// (check.h) is the referee. Cell lists keep the order they were given in, so that
// plan_to_json(plan_from_json(j)) == j for any j written by plan_to_json.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "somaplan/plan/plan.h"
#include "somaplan/geometry/robot.h"

namespace somaplan {

// The value of the plan's "format" key; readers refuse any other.
inline constexpr const char* kPlanFormat = "somaplan-plan/1";

nlohmann::json plan_to_json(const Plan& plan);
Plan plan_from_json(const nlohmann::json& j);

// Robot settings: every field of RobotSettings under its own name. Reading: a missing key takes
// its default, an unknown key is an error naming it, values are range-checked (positive lengths,
// max_manipulations >= 0, wrist_roll_min_deg <= wrist_roll_max_deg, ...). where is the path
// prefix used in error messages.
nlohmann::json robot_to_json(const RobotSettings& robot);
RobotSettings robot_from_json(const nlohmann::json& j, const std::string& where = "robot");

// A layout: [{"part": name, "location": name, "cells": [[x,y,z], ...]}, ...].
nlohmann::json layout_to_json(const Layout& layout);
Layout layout_from_json(const nlohmann::json& j, const std::string& where = "layout");

// Pieces shared by the readers above, public because the API layer reads the same shapes.
nlohmann::json grasp_to_json(const Grasp& g);
Grasp grasp_from_json(const nlohmann::json& j, const std::string& where);
const char* to_string(FingerAxis a);  // "x" or "y"

}  // namespace somaplan
