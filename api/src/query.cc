#include "somaplan/api/query.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "somaplan/api/error.h"

namespace somaplan::api {

using nlohmann::json;

int page_limit(const Request& req) {
  auto it = req.query.find("limit");
  if (it == req.query.end()) return kDefaultPage;
  char* end = nullptr;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0' || v < 1 || v > kMaxPage)
    throw ApiError(400, "bad_query",
                   "limit must be an integer from 1 to " + std::to_string(kMaxPage),
                   {{"where", "limit"}});
  return static_cast<int>(v);
}

int64_t page_cursor(const Request& req) {
  auto it = req.query.find("cursor");
  if (it == req.query.end() || it->second.empty()) return 0;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(it->second.c_str(), &end, 10);
  if (*end != '\0' || v < 0 || errno == ERANGE)
    throw ApiError(400, "bad_query", "cursor must be a value of next_cursor from an earlier page",
                   {{"where", "cursor"}});
  return v;
}

json next_cursor(int64_t last_seq, size_t got, int limit) {
  return got == static_cast<size_t>(limit) ? json(std::to_string(last_seq)) : json(nullptr);
}

PlanFilter plan_filter(const Request& req) {
  PlanFilter f;
  auto get = [&](const char* name) -> const std::string* {
    auto it = req.query.find(name);
    return it == req.query.end() ? nullptr : &it->second;
  };
  for (auto [name, field] :
       {std::pair{"settings_hash", &f.settings_hash}, std::pair{"robot_hash", &f.robot_hash}})
    if (const std::string* v = get(name)) {
      if (!is_shape_hash(*v))  // the same form: a SHA-256 in lower-case hex
        throw ApiError(400, "bad_query",
                       std::string(name) +
                           " must be 64 lower-case hex digits (a SHA-256, as "
                           "planned_for." +
                           name + " lists it)",
                       {{"where", name}});
      *field = *v;
    }
  if (const std::string* v = get("cubit_mm")) {
    char* end = nullptr;
    errno = 0;
    const double mm = std::strtod(v->c_str(), &end);
    if (v->empty() || *end != '\0' || errno == ERANGE || !(mm > 0))
      throw ApiError(400, "bad_query", "cubit_mm must be a positive number of millimetres",
                     {{"where", "cubit_mm"}});
    f.cubit_mm = mm;
  }
  if (const std::string* v = get("puzzle")) {
    if (v->empty())
      throw ApiError(400, "bad_query",
                     "puzzle must name a library puzzle (GET /v1/figures), or be \"none\"",
                     {{"where", "puzzle"}});
    f.puzzle = *v;
  }
  if (const std::string* v = get("presentations")) {
    if (*v != "defaults" && *v != "job" && *v != "advice")
      throw ApiError(400, "bad_query", "presentations must be \"defaults\", \"job\" or \"advice\"",
                     {{"where", "presentations"}});
    f.presentations = *v;
  }
  return f;
}

bool is_hex_id(const std::string& s, const char* prefix) {
  const size_t n = std::strlen(prefix);
  if (s.size() != n + 16 || s.compare(0, n, prefix) != 0) return false;
  return std::all_of(s.begin() + n, s.end(),
                     [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

bool is_shape_hash(const std::string& s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace somaplan::api
