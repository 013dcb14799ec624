// docs/openapi.json as built into the daemon, served at GET /v1/openapi.json.
#pragma once

#include <string_view>

namespace somaplan::api {

std::string_view openapi_text();

}  // namespace somaplan::api
