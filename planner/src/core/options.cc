#include "somaplan/core/options.h"

#include <cerrno>
#include <cstdlib>

#include "somaplan/core/errors.h"

namespace somaplan {

long parse_integer_option(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end || errno == ERANGE || n < lo || n > hi) {
    throw InputError(
        "bad_option", option,
        "'" + text + "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  }
  return n;
}

}  // namespace somaplan
