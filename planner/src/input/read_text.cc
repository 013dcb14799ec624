// One reader for "a file, or '-' for standard input" (read_text.h).
#include "somaplan/input/read_text.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <system_error>
#include <utility>

#include "somaplan/core/errors.h"

namespace somaplan {

std::optional<std::string> read_text_or_stdin(const std::string& path) {
  return read_text_or_stdin(path, std::cin);
}

std::optional<std::string> read_text_or_stdin(const std::string& path,
                                              std::istream& standard_input) {
  std::ostringstream s;
  if (path == "-") {
    s << standard_input.rdbuf();
    return s.str();
  }
  // A directory opens as a file on Linux and reads as nothing: say it cannot be read instead.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  s << in.rdbuf();
  return s.str();
}

std::string read_text_or_throw(const std::string& path, const std::string& what) {
  std::optional<std::string> text = read_text_or_stdin(path);
  if (!text) throw InputError("unreadable", path, "cannot read " + what);
  return std::move(*text);
}

}  // namespace somaplan
