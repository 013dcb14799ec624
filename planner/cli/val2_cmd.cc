// somaplan val2 PLAN.json [-o OUT.v2] [--text] [--name NAME]: translate a plan into VAL II.
// The plan is checked first (check_plan): only a plan that obeys RULES.md is translated. The
// wrist's rolls are resolved (wrist.h); a roll range too narrow for the plan is an input error
// naming the step and motion. docs/val2.md defines the program.
#include <cctype>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/read_text.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/val2/val2.h"

namespace {

using namespace somaplan;

struct Val2CommandOptions {
  std::string path, out_path;
  bool text = false;
  Val2Options val2;
  long index = 0;
};

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 15 || !std::isalpha(static_cast<unsigned char>(n[0]))) return false;
  for (char c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_') return false;
  return true;
}

int run_val2(const Val2CommandOptions& o) {
  const std::string& path = o.path;
  const Val2Options& options = o.val2;
  const bool module = !o.text;
  if (!valid_name(options.program))
    throw InputError("usage", "--name",
                     "a VAL II program name is a letter then letters, digits, '.' or '_' "
                     "(at most 15), got '" +
                         options.program + "'");
  nlohmann::json j;
  const std::string text = read_text_or_throw(path, "the plan file");
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("bad_json", path, e.what());
  }
  if (j.is_array()) {
    if (j.empty()) throw InputError("empty", path, "the file holds an empty array of plans");
    if (static_cast<size_t>(o.index) >= j.size())
      throw InputError("usage", "--index",
                       "the file holds " + std::to_string(j.size()) +
                           " plans; --index must be from 0 to " + std::to_string(j.size() - 1) +
                           ", got " + std::to_string(o.index));
    j = nlohmann::json(j[o.index]);
  }
  const Plan plan = plan_from_json(j);
  if (auto v = check_plan(plan)) {
    std::fprintf(stderr, "somaplan val2: the plan breaks the rules, not translated: %s\n",
                 to_string(*v).c_str());
    return 1;
  }
  if (o.out_path.empty()) {
    const std::string program = val2_for_plan(plan, plan.robot, module, options);
    std::fwrite(program.data(), 1, program.size(), stdout);
  } else {
    write_val2_file(plan, plan.robot, o.out_path, module, options);
  }
  return 0;
}

}  // namespace

somaplan::cli::Run somaplan::cli::val2_command(CLI::App& cmd) {
  auto o = std::make_shared<Val2CommandOptions>();
  cmd.footer(
      "Translates a checked plan (docs/plan-format.md) into a VAL II module: the plan program,\n"
      "sinit with the plan's robot settings, and the behaviour library (docs/val2.md).\n"
      "Without -o the program goes to standard output.");
  cmd.add_option("PLAN.json", o->path, "the plan, or - for standard input")->required();
  cmd.add_option("-o", o->out_path, "write the file OUT.v2 (binary, exactly the bytes)");
  cmd.add_flag("--text", o->text,
               "plain text: no form feeds after programs, no closing SUB (0x1a)");
  cmd.add_option("--name", o->val2.program, "the plan program's name")->capture_default_str();
  cmd.add_option("--index", o->index,
                 "for a file holding an array of plans (plan --best K --json), plan I")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return [o] { return run_val2(*o); };
}
