// SHA-256 (FIPS 180-4), hex digest. Used for content keys (shape hash, request keys): collisions
// would serve one shape's plan for another, so a real hash, not FNV. Not used for secrets.
#pragma once

#include <string>
#include <string_view>

namespace somaplan::api {

std::string sha256_hex(std::string_view data);

}  // namespace somaplan::api
