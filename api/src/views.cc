#include "somaplan/api/views.h"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace somaplan::api {

using nlohmann::json;

std::string iso_time(double t) {
  if (t <= 0) return "";
  const std::time_t secs = static_cast<std::time_t>(t);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  const int ms = static_cast<int>((t - std::floor(t)) * 1000);
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

namespace {

json time_or_null(double t) {
  return t > 0 ? json(iso_time(t)) : json(nullptr);
}

}  // namespace

Response json_response(int status, const json& body) {
  Response r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

json job_view(const storage::JobRecord& j, const std::vector<storage::PlanRecord>* plans,
              double now) {
  const double started = j.started_at > 0 ? j.started_at : 0;
  const double end = j.finished_at > 0 ? j.finished_at : now;
  json timings = {
      {"created_at", iso_time(j.created_at)},
      {"started_at", time_or_null(j.started_at)},
      {"finished_at", time_or_null(j.finished_at)},
      {"queued_s",
       (started > 0 ? started : (j.finished_at > 0 ? j.finished_at : now)) - j.created_at},
      {"planning_s", started > 0 ? end - started : 0.0},
      {"total_s", end - j.created_at},
  };
  json v = {
      {"id", j.id},
      {"state", j.state},
      {"shape_hash", j.shape_hash},
      {"stage", j.stage},
      {"attempts", j.attempts},
      {"cancel_requested", j.cancel_requested},
      {"progress", {{"solutions_examined", j.solutions_examined}, {"plans_found", j.plans_found}}},
      {"timings", timings},
      {"error", j.error_json.empty() ? json(nullptr) : json::parse(j.error_json)},
      {"outcome", j.outcome_json.empty() ? json(nullptr) : json::parse(j.outcome_json)},
      {"source_job", j.source_job.empty() ? json(nullptr) : json(j.source_job)},
      {"links", {{"self", "/v1/jobs/" + j.id}, {"plans", "/v1/shapes/" + j.shape_hash + "/plans"}}},
  };
  if (plans) {
    json ids = json::array();
    for (const auto& p : *plans) ids.push_back(p.id);
    v["plans"] = ids;
  }
  return v;
}

json plan_summary(const storage::PlanRecord& p) {
  json v = {{"id", p.id},
            {"job_id", p.job_id},
            {"rank", p.rank},
            {"created_at", iso_time(p.created_at)},
            {"links", {{"self", "/v1/plans/" + p.id}, {"val2", "/v1/plans/" + p.id + "/val2"}}}};
  const json plan = json::parse(p.plan_json, nullptr, false);
  v["stats"] = plan.is_object() && plan.contains("stats") ? plan["stats"] : json(nullptr);
  return v;
}

}  // namespace somaplan::api
