// Reading a whole input file, or standard input where the path is "-" (every binary's file
// options take "-" the same way).
//
// Contract: the bytes as they are (binary mode, no size limit: the parsers bound what they
// read); std::nullopt when the path cannot be opened or is a directory. No exception and no
// message: each caller raises its own error, naming its option and file; read_text_or_throw
// is the one where the file itself is the place to name.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace somaplan {

std::optional<std::string> read_text_or_stdin(const std::string& path);

// The same, with standard_input read for "-" (std::cin above): tests pass a stream.
std::optional<std::string> read_text_or_stdin(const std::string& path,
                                              std::istream& standard_input);

// The same bytes, or InputError("unreadable", path, "cannot read " + what) where
// read_text_or_stdin gives nullopt, so what() names the file: "PATH: cannot read the file".
// what says which file it is to the user ("the plan file").
std::string read_text_or_throw(const std::string& path, const std::string& what = "the file");

}  // namespace somaplan
