// Whole-number command-line options, read the same way by every program of the project.
#pragma once

#include <string>

namespace somaplan {

// text as a whole number in lo..hi; otherwise InputError("bad_option", option,
// "'<text>' is not an integer in lo..hi").
long parse_integer_option(const std::string& option, const std::string& text, long lo, long hi);

}  // namespace somaplan
