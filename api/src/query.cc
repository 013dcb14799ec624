#include "somaplan/api/query.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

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
