#include "somaplan/api/routes.h"

namespace somaplan::api {
namespace {

constexpr RouteInfo kRoutes[] = {
    {"POST", "/v1/jobs", RouteId::post_job, false, ""},
    {"GET", "/v1/jobs", RouteId::list_jobs, false, "state,limit,cursor,order"},
    {"POST", "/v1/jobs:cancel", RouteId::cancel_jobs, false, ""},  // issue 15: bulk cancel
    {"GET", "/v1/jobs/{id}", RouteId::get_job, false, "wait"},
    {"GET", "/v1/jobs/{id}/request", RouteId::job_request, false, ""},  // issue 15
    {"DELETE", "/v1/jobs/{id}", RouteId::delete_job, false, ""},
    {"GET", "/v1/shapes/{hash}/plans", RouteId::shape_plans, false,
     "limit,cursor,settings_hash,robot_hash,cubit_mm,puzzle,presentations"},
    {"GET", "/v1/shapes/{hash}/solutions", RouteId::shape_solutions, false, "limit,cursor"},
    {"GET", "/v1/plans/{id}", RouteId::get_plan, false, ""},
    {"GET", "/v1/plans/{id}/val2", RouteId::get_val2, false, "format"},
    {"GET", "/v1/stats", RouteId::get_stats, false, "window"},
    {"GET", "/v1/workers", RouteId::list_workers, false, ""},  // issue 15
    {"GET", "/v1/figures", RouteId::list_figures, false, ""},
    {"GET", "/v1/openapi.json", RouteId::openapi, false, ""},
    {"GET", "/healthz", RouteId::healthz, true, ""},
    {"GET", "/readyz", RouteId::readyz, true, ""},
    {"GET", "/metrics", RouteId::metrics, true, ""},
};

}  // namespace

std::span<const RouteInfo> routes() {
  return kRoutes;
}

std::vector<std::string> unknown_query_parameters(const RouteInfo& route,
                                                  const std::map<std::string, std::string>& q) {
  const std::string known = std::string(",") + (route.query ? route.query : "") + ",";
  std::vector<std::string> out;
  for (const auto& [name, value] : q)  // a map: sorted
    if (name.empty() || name.find(',') != std::string::npos ||
        known.find("," + name + ",") == std::string::npos)
      out.push_back(name);
  return out;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  size_t start = 1;
  while (start <= path.size()) {
    size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    out.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

bool match_route(const char* pattern, const std::vector<std::string>& segments,
                 PathParams& params) {
  const auto parts = split_path(pattern);
  if (parts.size() != segments.size()) return false;
  PathParams p;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].size() > 2 && parts[i].front() == '{') {
      if (segments[i].empty()) return false;
      p[parts[i].substr(1, parts[i].size() - 2)] = segments[i];
    } else if (parts[i] != segments[i]) {
      return false;
    }
  }
  params = std::move(p);
  return true;
}

}  // namespace somaplan::api
