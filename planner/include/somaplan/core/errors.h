// The one error type that crosses the planner's boundary for bad input.
//
// Every parser and validator throws InputError with a message that says what was wrong and
// where (line and column of a text, JSON path, or the offending cell). Callers at the boundary
// (CLI, HTTP API) catch it and show message() as is. Internal invariant failures are not
// InputErrors: they are bugs and use assert / std::logic_error.
#pragma once

#include <stdexcept>
#include <string>

namespace somaplan {

class InputError : public std::runtime_error {
 public:
  // code is a short stable identifier for machines (e.g. "duplicate_cell", "not_connected");
  // where is a human-readable location ("line 3, column 5", "parts.ell.cells[2]", "") and is
  // already part of what().
  InputError(std::string code, std::string where, const std::string& message)
      : std::runtime_error(where.empty() ? message : where + ": " + message),
        code_(std::move(code)),
        where_(std::move(where)) {}

  const std::string& code() const { return code_; }
  const std::string& where() const { return where_; }

 private:
  std::string code_;
  std::string where_;
};

}  // namespace somaplan
