#include "problem_args.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <utility>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"
#include "somaplan/input/library.h"
#include "somaplan/input/read_text.h"

namespace somaplan::cli {

std::string read_text_file(const std::string& path, const std::string& option) {
  std::optional<std::string> text = read_text_or_stdin(path);
  if (!text) throw InputError("cannot_read", option, "cannot read file '" + path + "'");
  return std::move(*text);
}

void add_problem_options(CLI::App& cmd, ProblemOptions& o) {
  CLI::Option* shape =
      cmd.add_option("--shape", o.shape, "a shipped figure (somaplan figures lists them)");
  CLI::Option* shape_file = cmd.add_option(
      "--shape-file", o.shape_file, "the target: JSON or layered text (docs/input-formats.md)");
  shape->excludes(shape_file);
  CLI::Option* parts =
      cmd.add_option("--parts", o.parts, "a shipped puzzle (default: the figure's own, or soma)");
  CLI::Option* parts_file =
      cmd.add_option("--parts-file", o.parts_file, "the part set: JSON or lettered text");
  parts->excludes(parts_file);
}

Problem load_problem(const ProblemOptions& o) {
  if (o.shape.empty() == o.shape_file.empty()) {
    throw InputError("usage", "", "give exactly one of --shape NAME or --shape-file F");
  }
  if (o.shape_file == "-" && o.parts_file == "-") {
    throw InputError("usage", "--parts-file", "only one file can be standard input ('-')");
  }
  Problem out;
  std::string puzzle = "soma";
  if (!o.shape.empty()) {
    const Figure* f = find_figure(o.shape);
    if (!f) {
      throw InputError("unknown_figure", "--shape",
                       "no figure named '" + o.shape + "' (somaplan figures lists them)");
    }
    out.target = f->shape;
    puzzle = f->puzzle;
  } else {
    out.target = parse_shape(read_text_file(o.shape_file, "--shape-file"), o.shape_file);
  }
  if (!o.parts_file.empty()) {
    const std::string text = read_text_file(o.parts_file, "--parts-file");
    const size_t first = text.find_first_not_of(" \t\r\n");
    // JSON in any part-set form of docs/input-formats.md, a quoted puzzle name included.
    const bool json = first != std::string::npos &&
                      (text[first] == '{' || text[first] == '[' || text[first] == '"');
    out.parts = json ? parse_parts_json(text) : parse_parts_text(text);
  } else {
    const std::string name = o.parts.empty() ? puzzle : o.parts;
    const Puzzle* p = find_puzzle(name);
    if (!p) {
      throw InputError("unknown_puzzle", "--parts",
                       "no puzzle named '" + name + "' (somaplan figures lists them)");
    }
    out.parts = p->parts;
  }
  validate(out.target, out.parts, kDefaultMaxCells);
  return out;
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
