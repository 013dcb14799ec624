// Loading the problem (target and part set) from command-line options, shared by every
// subcommand that takes a shape.
//
// --shape NAME (a library figure) | --shape-file F (JSON or layered text, by content);
// --parts NAME (a library puzzle) | --parts-file F (JSON or lettered text). The part set defaults
// to the figure's own puzzle, and to the Soma parts for a shape file. Throws InputError naming
// the option for anything wrong; the parsers' own messages say where in the file.
#pragma once

#include <string>
#include <vector>

#include "commands.h"
#include "somaplan/geometry/parts.h"

namespace somaplan::cli {

struct Problem {
  Shape target;
  PartSet parts;
};

std::string read_text_file(const std::string& path, const std::string& option);

// Consumes the problem options; returns the other arguments in order. Validates target and
// parts against each other (parts.h validate).
std::vector<std::string> parse_problem(const Args& args, Problem* out);

// One letter per part for lettered text: the name's first letter, upper case, else another
// letter of the name, else the first free letter.
std::vector<char> part_letters(const PartSet& parts);

}  // namespace somaplan::cli
