// The route table: every method and path the API answers, as plain data. The server pairs each
// RouteId with its handler; the OpenAPI test reads the same table, so a route cannot be served
// without being documented, nor documented without being served.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

namespace somaplan::api {

enum class RouteId {
  post_job,
  list_jobs,
  get_job,
  delete_job,
  shape_plans,
  shape_solutions,
  get_plan,
  get_val2,
  get_stats,
  list_figures,  // issue 15
  cancel_jobs,   // issue 15: POST /v1/jobs:cancel
  job_request,   // issue 15: GET /v1/jobs/{id}/request
  list_workers,  // issue 15
  healthz,
  readyz,
  metrics,
  openapi,
};

struct RouteInfo {
  const char* method;
  const char* pattern;  // OpenAPI form: "/v1/jobs/{id}"
  RouteId id;
  bool probe;  // open even when reads need the token (liveness, readiness, metrics)
  // The query parameters it reads, comma-separated ("" = none). Any other is refused (400
  // unknown_query_parameter naming it): "?shape_hash=" must not silently list every job.
  const char* query;
};

// The names in q not in route's query list, sorted; empty when every one is known.
std::vector<std::string> unknown_query_parameters(const RouteInfo& route,
                                                  const std::map<std::string, std::string>& q);

// Every route, in the order they are matched (not OPTIONS, not the static files).
std::span<const RouteInfo> routes();

// Path parameters by name: {"id": "j_..."} for "/v1/jobs/{id}".
using PathParams = std::map<std::string, std::string>;

// "/v1/jobs/x" -> {"v1", "jobs", "x"}.
std::vector<std::string> split_path(const std::string& path);

// True when segments fit pattern; then params holds the pattern's {names}.
bool match_route(const char* pattern, const std::vector<std::string>& segments, PathParams& params);

}  // namespace somaplan::api
