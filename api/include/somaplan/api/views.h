// JSON views of stored records, as the API answers them (docs/api.md): plain functions of a
// record and the time, so they can be tested without a daemon.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "somaplan/api/http.h"
#include "somaplan/storage/records.h"

namespace somaplan::api {

// Seconds since the epoch as "2026-12-15T19:57:56.123Z"; "" for t <= 0 (not yet).
std::string iso_time(double t);

// A job: name, state, stage, progress, timings (against now for a job not finished), outcome,
// the request in brief, links; with plans (a single job's view), the ids of its plans in rank
// order, the target's cells and whether the layout is the default one.
nlohmann::json job_view(const storage::JobRecord& j, const std::vector<storage::PlanRecord>* plans,
                        double now);

// The shipped library (GET /v1/figures): {"puzzles": [...], "figures": [...]}, each figure with
// its cells; the same document as `somaplan figures --json`.
nlohmann::json library_view();

// Why a run found no plan, in words with the counts, from a job's outcome (solutions_examined,
// placements_unreachable, failures by rule): "no solution exists ...", "every solution needs an
// orientation no regrasp reaches ...", "of N solutions examined: for every solution,
// support/finger/gripper clearance fails for every order (finger_clearance N)". "" for a
// non-object.
std::string no_plan_reason(const nlohmann::json& outcome);

// A plan in a list: ids, rank, links, the plan's own stats and what it was planned for
// (planned_for.h: settings hash, robot, layout, part set).
nlohmann::json plan_summary(const storage::PlanRecord& p);

// A JSON answer (invalid UTF-8 in strings replaced, never thrown on).
Response json_response(int status, const nlohmann::json& body);

}  // namespace somaplan::api
