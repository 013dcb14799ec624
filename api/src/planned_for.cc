#include "somaplan/api/planned_for.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "somaplan/api/sha256.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::api {

using nlohmann::json;

namespace {

// How long the planner looked, not what the cell is (see the header).
constexpr const char* kSearchBudgets[] = {"solution_budget_s", "job_deadline_s"};

json normalised_cells(const json& cells, const std::string& where) {
  return cells_to_json(normalize(cells_from_json(cells, where)));
}

std::string hash_of(const json& canonical) {
  return sha256_hex(canonical.dump());
}

}  // namespace

json canonical_robot(const json& robot) {
  json r = robot_to_json(robot_from_json(robot, "robot"));
  for (const char* k : kSearchBudgets) r.erase(k);
  return r;
}

std::string robot_hash(const json& robot) {
  return hash_of(json{{"robot", canonical_robot(robot)}});
}

std::string puzzle_of_parts(const json& parts) {
  for (const Puzzle& p : puzzles())
    if (parts_to_json(p.parts) == parts) return p.name;
  return "";
}

std::string robot_brief(const json& r) {
  if (!r.is_object()) return "";
  std::string s;
  const int m = r.value("max_manipulations", -1);
  if (m == 0)
    s = "no regrasp";
  else if (m > 0)
    s = "at most " + std::to_string(m) + (m == 1 ? " regrasp" : " regrasps") + " per part";
  s += r.value("allow_tilt", true) ? ", tilt" : ", no tilt";
  s += r.value("allow_last_push", true) ? ", last part may be pushed" : ", no push";
  return s;
}

namespace {

// The cubit first: the setting a program for another cell most often gets wrong.
std::string cell_brief(const json& r) {
  std::string s;
  if (r.is_object() && r.contains("cubit_mm") && r["cubit_mm"].is_number()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "cubit %g mm, ", r["cubit_mm"].get<double>());
    s = buf;
  }
  return s + robot_brief(r);
}

}  // namespace

json planned_for(const json& plan) {
  if (!plan.is_object() || !plan.contains("robot") || !plan.contains("parts") ||
      !plan.contains("steps") || !plan["parts"].is_array() || !plan["steps"].is_array())
    return nullptr;
  try {
    const json robot = canonical_robot(plan["robot"]);

    json parts = json::array();
    for (const json& p : plan["parts"])
      parts.push_back(
          {{"name", p.at("name")}, {"cells", normalised_cells(p.at("cells"), "parts")}});
    std::sort(parts.begin(), parts.end(),
              [](const json& a, const json& b) { return a["name"] < b["name"]; });

    json presentations = json::array(), brief = json::array();
    for (const json& s : plan["steps"]) {
      presentations.push_back({{"part", s.at("part")},
                               {"location", s.at("location")},
                               {"cells", normalised_cells(s.at("presented"), "steps.presented")}});
      brief.push_back({{"part", s.at("part")}, {"location", s.at("location")}});
    }
    const auto by_part = [](const json& a, const json& b) { return a["part"] < b["part"]; };
    std::sort(presentations.begin(), presentations.end(), by_part);
    std::sort(brief.begin(), brief.end(), by_part);

    json names = json::array();
    for (const json& p : plan["parts"]) names.push_back(p.at("name"));
    const std::string puzzle = puzzle_of_parts(plan["parts"]);
    const json origin = plan.value("origin", json::object());
    return {
        {"settings_hash",
         hash_of(json{{"robot", robot}, {"parts", parts}, {"presentations", presentations}})},
        {"robot_hash", hash_of(json{{"robot", robot}})},
        {"robot", plan["robot"]},
        {"robot_brief", cell_brief(plan["robot"])},
        {"robot_origin", origin.value("robot", "job")},
        {"layout", {{"origin", origin.value("presentations", "job")}, {"presentations", brief}}},
        {"parts",
         {{"count", names.size()},
          {"names", names},
          {"puzzle", puzzle.empty() ? json(nullptr) : json(puzzle)}}},
    };
  } catch (const json::exception&) {
    return nullptr;
  } catch (const InputError&) {
    return nullptr;
  }
}

bool plan_matches(const PlanFilter& f, const json& pf) {
  if (f.empty()) return true;
  if (!pf.is_object()) return false;
  if (!f.settings_hash.empty() && pf.value("settings_hash", "") != f.settings_hash) return false;
  if (!f.robot_hash.empty() && pf.value("robot_hash", "") != f.robot_hash) return false;
  if (f.cubit_mm) {
    const json c = pf.value("robot", json::object()).value("cubit_mm", json(nullptr));
    if (!c.is_number()) return false;
    // The number the client gave, to the last few bits: a cubit is either this one or not.
    const double mm = c.get<double>();
    if (std::fabs(mm - *f.cubit_mm) > 1e-9 * std::max(1.0, std::fabs(mm))) return false;
  }
  if (!f.puzzle.empty()) {
    const json p = pf.value("parts", json::object()).value("puzzle", json(nullptr));
    if ((p.is_string() ? p.get<std::string>() : std::string("none")) != f.puzzle) return false;
  }
  if (!f.presentations.empty() &&
      pf.value("layout", json::object()).value("origin", "") != f.presentations)
    return false;
  return true;
}

}  // namespace somaplan::api
