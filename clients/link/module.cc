#include "link/module.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "link/dialogue.h"
#include "somaplan/core/errors.h"

namespace somaplan::link {

namespace {

std::string trim_right(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string where(int line) {
  return "line " + std::to_string(line);
}

}  // namespace

std::vector<Program> parse_module(const std::string& file) {
  // Adept's disk format ends each program with a form feed and the file with SUB (0x1a): they
  // separate programs and carry nothing, so they are dropped before reading lines.
  std::string text;
  text.reserve(file.size());
  for (char c : file)
    if (c != '\f' && c != '\x1a') text += c;
  std::vector<Program> programs;
  std::set<std::string> names;
  bool inside = false;
  int number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string line = trim_right(text.substr(start, nl - start));
    start = nl + 1;
    ++number;
    size_t lead = line.find_first_not_of(" \t");
    std::string word = lead == std::string::npos ? "" : upper(line.substr(lead));
    if (word.rfind(".PROGRAM", 0) == 0 && (word.size() == 8 || word[8] == ' ' || word[8] == '\t')) {
      if (inside)
        throw InputError("bad_module", where(number),
                         ".PROGRAM inside program '" + programs.back().name + "' (missing .END)");
      std::string rest = line.substr(lead + 8);
      size_t open = rest.find('('), close = rest.rfind(')');
      std::string name = rest.substr(0, open);
      name.erase(0, name.find_first_not_of(" \t"));
      name = trim_right(name);
      if (open == std::string::npos || close == std::string::npos || close < open ||
          rest.find_first_not_of(" \t", close + 1) != std::string::npos)
        throw InputError("bad_module", where(number),
                         "malformed program header '" + line + "' (expected .PROGRAM name(...))");
      if (!valid_program_name(name))
        throw InputError("bad_module", where(number),
                         "'" + name +
                             "' is not a program name (a letter, then letters, digits, "
                             "'.' or '_', at most 15 characters)");
      if (!names.insert(upper(name)).second)
        throw InputError("bad_module", where(number), "program '" + name + "' defined twice");
      programs.push_back({name, rest.substr(open + 1, close - open - 1), {}});
      inside = true;
      continue;
    }
    if (word == ".END") {
      if (!inside) throw InputError("bad_module", where(number), ".END outside any program");
      inside = false;
      continue;
    }
    if (inside) {
      programs.back().body.push_back(line);
      continue;
    }
    if (lead == std::string::npos || line[lead] == ';') continue;
    throw InputError("bad_module", where(number),
                     "'" + line + "' is outside any program (expected .PROGRAM)");
  }
  if (inside)
    throw InputError("bad_module", where(number),
                     "program '" + programs.back().name + "' has no .END");
  if (programs.empty()) throw InputError("bad_module", "", "the module holds no program");
  return programs;
}

std::string module_text(const std::vector<Program>& programs) {
  std::string out;
  for (const Program& p : programs) {
    out += program_header(p.name, p.params) + "\n";
    for (const std::string& l : p.body) out += l + "\n";
    out += std::string(kProgramEnd) + "\n";
  }
  return out;
}

}  // namespace somaplan::link
