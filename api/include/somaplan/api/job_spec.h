// A planning job as the engine sees it: plain, resolved inputs (explicit parts, explicit
// layout, every robot setting) and the keys that identify it.
//
// The API layer parses a request body into a JobSpec; the engine stores spec_to_json() with the
// job and a worker reads it back with spec_from_json(), so a job that survives a crash runs with
// exactly the inputs that were accepted.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "somaplan/assemble/assembly.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/geometry/robot.h"

namespace somaplan::api {

struct JobSpec {
  Shape shape;  // as submitted (sorted cells, the caller's frame)
  PartSet parts;
  Layout layout;  // with advise: the default layout, the advice's starting point
  RobotSettings robot;
  PlanOptions options;
  // "layout": "advise" (docs/api.md): the engine asks for presentation advice (advise.h) and
  // plans with the advised layout.
  bool advise = false;
};

// Form: {"shape": {"name", "cells"}, "parts": [...], "layout": [...], "robot": {...},
//        "options": {"best_k", "boredom", "max_solutions"}}; layout sorted by part name.
nlohmann::json spec_to_json(const JobSpec& spec);
JobSpec spec_from_json(const nlohmann::json& j);  // throws InputError

// The keys, all SHA-256 hex of a canonical JSON text:
// - shape_hash: the shape's canonical table form (canonical_table_form in plan_transform.h):
//   the same for the shape anywhere on the table and turned about the vertical.
// - input_key: everything that decides the plans, with the shape in canonical form: the cache
//   key (a job with the same input_key is answered by moving the cached plans).
// - exact_key: the same with the shape as given: an identical request.
// The shape's name is in none of them (it changes no plan).
struct JobKeys {
  std::string shape_hash;
  std::string input_key;
  std::string exact_key;
};
JobKeys job_keys(const JobSpec& spec);

std::string shape_hash(const Cells& cells);

}  // namespace somaplan::api
