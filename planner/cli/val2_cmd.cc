// somaplan val2 PLAN.json [-o OUT.v2] [--text] [--name NAME]: translate a plan into VAL II.
// The plan is checked first (check_plan): only a plan that obeys RULES.md is translated. The
// wrist's rolls are resolved (wrist.h); a roll range too narrow for the plan is an input error
// naming the step and motion. docs/val2.md defines the program.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/val2/val2.h"

namespace {

constexpr const char* kUsage =
    "usage: somaplan val2 PLAN.json [-o OUT.v2] [--text] [--name NAME] [--index I]\n"
    "\n"
    "Translates a checked plan (docs/plan-format.md) into a VAL II module: the plan program,\n"
    "sinit with the plan's robot settings, and the behaviour library (docs/val2.md).\n"
    "PLAN.json may be '-' for standard input. Without -o the program goes to standard output.\n"
    "  -o OUT.v2    write the file (binary, exactly the bytes)\n"
    "  --text       plain text: no form feeds after programs, no closing SUB (0x1a)\n"
    "  --name NAME  the plan program's name (default plan)\n"
    "  --index I    for a file holding an array of plans (plan --best K --json), plan I\n"
    "               (default 0)\n";

std::string read_text(const std::string& path) {
  std::ostringstream s;
  if (path == "-") {
    s << std::cin.rdbuf();
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw somaplan::InputError("unreadable", path, "cannot open the plan file");
    s << in.rdbuf();
  }
  return s.str();
}

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 15 || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  for (char c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_') return false;
  return true;
}

}  // namespace

int somaplan::cli::val2_command(const Args& args) {
  std::string path, out_path;
  bool module = true;
  Val2Options options;
  std::string index_text = "0";
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--text") {
      module = false;
    } else if (a == "-o" || a == "--name" || a == "--index") {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "somaplan val2: %s needs a value\n%s", a.c_str(), kUsage);
        return 2;
      }
      (a == "-o" ? out_path : a == "--name" ? options.program : index_text) = args[++i];
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "somaplan val2: unknown option '%s'\n%s", a.c_str(), kUsage);
      return 2;
    } else if (path.empty()) {
      path = a;
    } else {
      std::fprintf(stderr, "somaplan val2: more than one plan file given\n%s", kUsage);
      return 2;
    }
  }
  if (path.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (!valid_name(options.program))
    throw InputError("usage", "--name",
                     "a VAL II program name is a letter then letters, digits, '.' or '_' "
                     "(at most 15), got '" +
                         options.program + "'");
  nlohmann::json j;
  const std::string text = read_text(path);
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("bad_json", path, e.what());
  }
  if (j.is_array()) {
    size_t used = 0;
    long index = -1;
    try {
      index = std::stol(index_text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (j.empty()) throw InputError("empty", path, "the file holds an empty array of plans");
    if (used != index_text.size() || index < 0 || static_cast<size_t>(index) >= j.size())
      throw InputError("usage", "--index",
                       "the file holds " + std::to_string(j.size()) +
                           " plans; --index must be from 0 to " + std::to_string(j.size() - 1) +
                           ", got '" + index_text + "'");
    j = nlohmann::json(j[index]);
  }
  const Plan plan = plan_from_json(j);
  if (auto v = check_plan(plan)) {
    std::fprintf(stderr, "somaplan val2: the plan breaks the rules, not translated: %s\n",
                 to_string(*v).c_str());
    return 1;
  }
  if (out_path.empty()) {
    const std::string program = val2_for_plan(plan, plan.robot, module, options);
    std::fwrite(program.data(), 1, program.size(), stdout);
  } else {
    write_val2_file(plan, plan.robot, out_path, module, options);
  }
  return 0;
}
