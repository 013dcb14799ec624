// Loading the problem (target and part set) from command-line options, shared by every
// subcommand that takes a shape.
//
// --shape NAME (a library figure) | --shape-file F (JSON or layered text, by content);
// --parts NAME (a library puzzle) | --parts-file F (JSON or lettered text). The part set defaults
// to the figure's own puzzle, and to the Soma parts for a shape file. A file may be '-' for
// standard input. load_problem throws InputError naming the option for anything wrong; the
// parsers' own messages say where in the file.
#pragma once

#include <string>
#include <vector>

#include "commands.h"
#include "somaplan/geometry/parts.h"

namespace somaplan::cli {

struct ProblemOptions {
  std::string shape, shape_file, parts, parts_file;
};

struct Problem {
  Shape target;
  PartSet parts;
};

// The whole file, or standard input for "-"; InputError("cannot_read", option) otherwise.
std::string read_text_file(const std::string& path, const std::string& option);

void add_problem_options(CLI::App& cmd, ProblemOptions& o);

// Reads the files and looks up the names; validates target and parts against each other
// (parts.h validate).
Problem load_problem(const ProblemOptions& o);

// One letter per part for lettered text: the name's first letter, upper case, else another
// letter of the name, else the first free letter.
std::vector<char> part_letters(const PartSet& parts);

}  // namespace somaplan::cli
