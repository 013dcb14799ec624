// What a stored plan was planned for, read from the plan JSON itself (docs/api.md, "Plans of a
// shape"): the robot settings, the presentations (the layout) and the part set, with one hash
// over them. A shape's plans span every cubit, layout and part set it was ever planned under; a
// lab must be sent a program made for its own cell, so each listed plan says which cell that is
// and a client can ask for exactly those plans.
//
// settings_hash: SHA-256 (lower-case hex) of the JSON text, keys sorted and no spaces, of
//   {"parts": [...], "presentations": [...], "robot": {...}}
// - robot: the plan's robot read back through robot_from_json and written by robot_to_json (so
//   every setting is present and each number prints one way), without the search budgets
//   solution_budget_s and job_deadline_s: they say how long the planner looked, not what the
//   cell is, and two plans that differ only there are programs for the same cell.
// - parts: {"name", "cells"} sorted by name, cells normalised (geometry.h normalize).
// - presentations: one {"part", "location", "cells"} per step, sorted by part, cells normalised
//   (a presentation's translation within its location's frame carries no meaning, plan.h).
// robot_hash: the same over {"robot": {...}} alone, for a client that knows its robot settings
// but not its layout.
//
// Shared by the daemon (the list and its filters) and somaplan-client (--robot FILE), so both
// compute the hashes with the same code.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace somaplan::api {

// The robot settings as the hashes see them (see above). Throws InputError for settings
// robot_from_json refuses (an unknown key, a value out of its range), naming the field.
nlohmann::json canonical_robot(const nlohmann::json& robot);

// SHA-256 of {"robot": canonical_robot(robot)}. Throws as canonical_robot does.
std::string robot_hash(const nlohmann::json& robot);

// The robot settings that decide most verdicts (RULES.md 4 and 5), in a few words: "at most 2
// regrasps per part, tilt, last part may be pushed" (a job's request brief; a plan's
// planned_for.robot_brief puts "cubit 25.4 mm, " before it).
std::string robot_brief(const nlohmann::json& robot);

// The library puzzle whose parts these are ([{"name","cells"}] as parts_to_json writes them),
// else "".
std::string puzzle_of_parts(const nlohmann::json& parts);

// A plan's "planned_for" member (docs/api.md): settings_hash, robot_hash, robot (as stored),
// robot_brief, layout {origin, presentations: [{part, location}]}, parts {count, names,
// puzzle}. null when plan is not a readable plan (no robot, parts or steps).
nlohmann::json planned_for(const nlohmann::json& plan);

// Narrows a shape's plans to one cell (GET /v1/shapes/{hash}/plans?...): every field given must
// match; an empty filter matches every plan.
struct PlanFilter {
  std::string settings_hash;
  std::string robot_hash;
  std::optional<double> cubit_mm;
  std::string puzzle;         // the part set's library puzzle ("soma"), or "none" for others
  std::string presentations;  // the layout's origin: "defaults", "job" or "advice"
  bool empty() const {
    return settings_hash.empty() && robot_hash.empty() && !cubit_mm && puzzle.empty() &&
           presentations.empty();
  }
};

// Whether a plan's planned_for (null: unreadable, matched only by an empty filter) passes f.
bool plan_matches(const PlanFilter& f, const nlohmann::json& planned_for);

}  // namespace somaplan::api
