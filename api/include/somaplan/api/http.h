// The HTTP exchange as plain data: what the listener parsed, what the API answers. No Beast here:
// the API layer is testable without a socket and the listener knows no routes.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace somaplan::api {

struct Request {
  std::string method;                          // "GET", "POST", ... as sent
  std::string path;                            // the target before '?', not decoded
  std::map<std::string, std::string> query;    // decoded; a repeated key keeps its last value
  std::map<std::string, std::string> headers;  // names lower-cased
  std::string body;
  std::string remote;  // "address:port", for logs

  // "" when absent.
  std::string header(const std::string& lower_name) const {
    auto it = headers.find(lower_name);
    return it == headers.end() ? std::string() : it->second;
  }
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  // A long poll (GET /v1/jobs/{id}?wait=S): when set, this response is not sent. The listener
  // calls poll(false, out) on a timer about every 100 ms (no thread waits) until it returns true,
  // then sends out; once poll_for_s has passed it calls poll(true, out), which always fills out.
  std::function<bool(bool last, Response& out)> poll;
  double poll_for_s = 0;
};

// Splits "a=1&b=x%20y" into decoded pairs; false on a malformed %-escape.
bool parse_query(const std::string& query, std::map<std::string, std::string>& out);

// Decodes %XX and (when plus_is_space) '+'; false on a malformed escape.
bool percent_decode(const std::string& in, std::string& out, bool plus_is_space);

}  // namespace somaplan::api
