// The physical range of every number a job request may set: robot settings, options and the
// layout's cell coordinates. One table, read by the request parser (a value outside its range is
// refused with 400 out_of_range naming the field and the range) and by the tests, which check
// that docs/openapi.json states the same minimum and maximum for every field.
#pragma once

#include <span>
#include <string>

#include <nlohmann/json.hpp>

namespace somaplan::api {

struct FieldRange {
  const char* field;  // as in a request: "robot.cubit_mm", "options.best_k", "layout[].cells[][]"
  double min, max;    // inclusive
  bool integer;       // a whole number
  const char* unit;   // "mm", "cubits", "deg", "s"; "" for counts and cells
};

std::span<const FieldRange> field_ranges();

// The range of field, nullptr when it has none.
const FieldRange* find_range(const std::string& field);

// "from 5 to 200 mm": the words every refusal uses.
std::string range_text(const FieldRange& r);

// Throws InputError at where ("robot.cubit_mm", "layout[2].cells[0][1]"): wrong_type when value
// is not a number (or not whole for an integer field), out_of_range when outside r.
void check_range(const nlohmann::json& value, const FieldRange& r, const std::string& where);

}  // namespace somaplan::api
