#include "somaplan/api/job_spec.h"

#include <algorithm>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/assemble/plan_transform.h"
#include "somaplan/api/sha256.h"

namespace somaplan::api {
namespace {

using nlohmann::json;

Layout sorted_layout(Layout layout) {
  std::sort(layout.begin(), layout.end(),
            [](const Presentation& a, const Presentation& b) { return a.part < b.part; });
  return layout;
}

json options_to_json(const PlanOptions& o) {
  return {{"best_k", o.best_k}, {"boredom", o.boredom}, {"max_solutions", o.max_solutions}};
}

// Everything but the shape, in the one order the keys hash.
json rest_to_json(const JobSpec& spec) {
  json j = {{"parts", parts_to_json(spec.parts)},
            {"layout", layout_to_json(sorted_layout(spec.layout))},
            {"robot", robot_to_json(spec.robot)},
            {"options", options_to_json(spec.options)}};
  // Only when asked, so that the keys of every other job stay what they were.
  if (spec.advise) j["advise"] = true;
  return j;
}

const json& member(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw InputError("missing_key", "", std::string("stored job lacks \"") + key + "\"");
  return j.at(key);
}

}  // namespace

json spec_to_json(const JobSpec& spec) {
  json j = rest_to_json(spec);
  j["shape"] = shape_to_json(spec.shape);
  return j;
}

JobSpec spec_from_json(const json& j) {
  JobSpec spec;
  const json& shape = member(j, "shape");
  spec.shape.name = shape.value("name", "");
  spec.shape.cells = sorted(cells_from_json(member(shape, "cells"), "shape.cells"));
  spec.parts = parse_parts_json(member(j, "parts").dump());
  spec.layout = layout_from_json(member(j, "layout"));
  spec.robot = robot_from_json(member(j, "robot"));
  const json& o = member(j, "options");
  spec.options.best_k = o.at("best_k").get<int>();
  spec.options.boredom = o.at("boredom").get<bool>();
  spec.options.max_solutions = o.at("max_solutions").get<uint64_t>();
  spec.advise = j.value("advise", false);
  return spec;
}

std::string shape_hash(const Cells& cells) {
  return sha256_hex("shape:" + cells_to_json(canonical_table_form(cells)).dump());
}

JobKeys job_keys(const JobSpec& spec) {
  JobKeys k;
  k.shape_hash = shape_hash(spec.shape.cells);
  json rest = rest_to_json(spec);
  rest["shape"] = cells_to_json(canonical_table_form(spec.shape.cells));
  k.input_key = sha256_hex("input:" + rest.dump());
  rest["shape"] = cells_to_json(sorted(spec.shape.cells));
  k.exact_key = sha256_hex("exact:" + rest.dump());
  return k;
}

}  // namespace somaplan::api
