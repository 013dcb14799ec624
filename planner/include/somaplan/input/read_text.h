// Reading a whole input file, or standard input where the path is "-" (every binary's file
// options take "-" the same way).
//
// Contract: the bytes as they are (binary mode, no size limit: the parsers bound what they
// read); std::nullopt when the path cannot be opened or is a directory. No exception and no
// message: each caller raises its own error, naming its option and file.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace somaplan {

std::optional<std::string> read_text_or_stdin(const std::string& path);

// The same, with standard_input read for "-" (std::cin above): tests pass a stream.
std::optional<std::string> read_text_or_stdin(const std::string& path,
                                              std::istream& standard_input);

}  // namespace somaplan
