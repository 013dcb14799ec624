#include "somaplan/api/ranges.h"

#include <cmath>
#include <cstdio>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"

namespace somaplan::api {
namespace {

// Why each bound: a cubie the fingers can hold is 5 to 200 mm (the source's is 25.4); pads,
// finger reach and allowances are fractions of one cubit (a finger has one cubit of room,
// RULES.md 3, so nothing reaches further, and a pad over half a cubit exceeds the patting
// capture range); the wrist rolls at most two turns either way; a solution's budget is at most
// an hour and a job's deadline at most a day. max_manipulations and best_k keep the planner's
// own limits; cell coordinates keep the input readers' (io.h kMaxCoordinate).
constexpr FieldRange kRanges[] = {
    {"robot.cubit_mm", 5, 200, false, "mm"},
    {"robot.pad_cubits", 0, 0.5, false, "cubits"},
    {"robot.grip_depth_cubits", 0.05, 1, false, "cubits"},
    {"robot.finger_spring_cubits", 0, 1, false, "cubits"},
    {"robot.drop_cubits", 0, 1, false, "cubits"},
    {"robot.max_manipulations", 0, 16, true, ""},
    {"robot.wrist_roll_min_deg", -720, 720, true, "deg"},
    {"robot.wrist_roll_max_deg", -720, 720, true, "deg"},
    {"robot.solution_budget_s", 0.001, 3600, false, "s"},
    {"robot.job_deadline_s", 0.001, 86400, false, "s"},
    {"options.best_k", 1, 16, true, ""},
    {"options.solution_budget_s", 0.001, 3600, false, "s"},
    {"options.deadline_s", 0.001, 86400, false, "s"},
    {"options.max_solutions", 0, 1099511627776.0, true, ""},  // 2^40
    {"layout[].cells[][]", -kMaxCoordinate, kMaxCoordinate, true, ""},
};

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

std::span<const FieldRange> field_ranges() {
  return kRanges;
}

const FieldRange* find_range(const std::string& field) {
  for (const FieldRange& r : kRanges)
    if (field == r.field) return &r;
  return nullptr;
}

std::string range_text(const FieldRange& r) {
  std::string s = "from " + number_text(r.min) + " to " + number_text(r.max);
  if (*r.unit) s += std::string(" ") + r.unit;
  return s;
}

void check_range(const nlohmann::json& value, const FieldRange& r, const std::string& where) {
  const std::string expected =
      std::string("expected ") + (r.integer ? "an integer " : "a number ") + range_text(r);
  if (!value.is_number())
    throw InputError("wrong_type", where, expected + ", got " + value.type_name());
  const double d = value.get<double>();
  if (r.integer && !value.is_number_integer() && std::isfinite(d) && d != std::floor(d))
    throw InputError("wrong_type", where, expected + ", got " + value.dump());
  // Integers compare in their own type: one beyond 2^53 must not round into the range.
  bool inside;
  if (value.is_number_unsigned())
    inside = r.max >= 0 && value.get<uint64_t>() <= static_cast<uint64_t>(r.max) &&
             (r.min <= 0 || value.get<uint64_t>() >= static_cast<uint64_t>(r.min));
  else if (value.is_number_integer())
    inside = value.get<int64_t>() >= static_cast<int64_t>(r.min) &&
             value.get<int64_t>() <= static_cast<int64_t>(r.max);
  else
    inside = std::isfinite(d) && d >= r.min && d <= r.max;
  if (!inside)
    throw InputError(
        "out_of_range", where,
        value.dump() + " is outside the range " + range_text(r) + (r.integer ? " (integer)" : ""));
}

}  // namespace somaplan::api
