#include "problem_args.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"

namespace somaplan::cli {

std::string read_text_file(const std::string& path, const std::string& option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot_read", option, "cannot read file '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> parse_problem(const Args& args, Problem* out) {
  std::vector<std::string> rest;
  std::string shape, shape_file, parts, parts_file;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string* slot = a == "--shape"        ? &shape
                        : a == "--shape-file" ? &shape_file
                        : a == "--parts"      ? &parts
                        : a == "--parts-file" ? &parts_file
                                              : nullptr;
    if (!slot) {
      rest.push_back(a);
      continue;
    }
    if (i + 1 >= args.size()) throw InputError("usage", a, "option " + a + " needs a value");
    *slot = args[++i];
  }
  if (shape.empty() == shape_file.empty()) {
    throw InputError("usage", "", "give exactly one of --shape NAME or --shape-file F");
  }
  if (!parts.empty() && !parts_file.empty()) {
    throw InputError("usage", "", "give at most one of --parts NAME or --parts-file F");
  }
  std::string puzzle = "soma";
  if (!shape.empty()) {
    const Figure* f = find_figure(shape);
    if (!f) {
      throw InputError("unknown_figure", "--shape",
                       "no figure named '" + shape + "' (somaplan figures lists them)");
    }
    out->target = f->shape;
    puzzle = f->puzzle;
  } else {
    out->target = parse_shape(read_text_file(shape_file, "--shape-file"), shape_file);
  }
  if (!parts_file.empty()) {
    const std::string text = read_text_file(parts_file, "--parts-file");
    const size_t first = text.find_first_not_of(" \t\r\n");
    // JSON in any part-set form of docs/input-formats.md, a quoted puzzle name included.
    const bool json = first != std::string::npos &&
                      (text[first] == '{' || text[first] == '[' || text[first] == '"');
    out->parts = json ? parse_parts_json(text) : parse_parts_text(text);
  } else {
    const std::string name = parts.empty() ? puzzle : parts;
    const Puzzle* p = find_puzzle(name);
    if (!p) {
      throw InputError("unknown_puzzle", "--parts",
                       "no puzzle named '" + name + "' (somaplan figures lists them)");
    }
    out->parts = p->parts;
  }
  validate(out->target, out->parts, kDefaultMaxCells);
  return rest;
}

std::vector<char> part_letters(const PartSet& parts) {
  std::vector<char> letters;
  auto taken = [&](char c) {
    return std::find(letters.begin(), letters.end(), c) != letters.end();
  };
  for (const Part& p : parts) {
    char pick = 0;
    for (char c : p.name) {
      const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (std::isalpha(static_cast<unsigned char>(u)) && !taken(u)) {
        pick = u;
        break;
      }
    }
    for (char c = 'A'; !pick && c <= 'Z'; ++c) {
      if (!taken(c)) pick = c;
    }
    for (char c = 'a'; !pick && c <= 'z'; ++c) {
      if (!taken(c)) pick = c;
    }
    letters.push_back(pick ? pick : '?');
  }
  return letters;
}

}  // namespace somaplan::cli
