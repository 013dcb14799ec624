// The one error shape of the API: {"error": {"code", "message", "details"}} with its status.
//
// Handlers throw ApiError; the router turns it (and InputError, as 400 with the planner's code
// and details.where) into a response. Codes are short stable identifiers for machines.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "somaplan/api/http.h"

namespace somaplan::api {

class ApiError : public std::runtime_error {
 public:
  ApiError(int http_status, std::string error_code, const std::string& message,
           nlohmann::json error_details = nlohmann::json::object(),
           std::vector<std::pair<std::string, std::string>> extra_headers = {})
      : std::runtime_error(message),
        status(http_status),
        code(std::move(error_code)),
        details(std::move(error_details)),
        headers(std::move(extra_headers)) {}

  int status;
  std::string code;
  nlohmann::json details;
  std::vector<std::pair<std::string, std::string>> headers;  // e.g. Allow, Retry-After
};

Response error_response(int status, const std::string& code, const std::string& message,
                        const nlohmann::json& details = nlohmann::json::object());
Response error_response(const ApiError& e);

}  // namespace somaplan::api
