// somaplan check PLAN.json [--json]: replay a plan against RULES.md (check.h).
// Exit 0 and "OK" when every rule holds; exit 1 and the first broken rule otherwise; exit 2 for a
// file that cannot be read or is not a plan (plan_json.h says which field).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "somaplan/check/check.h"
#include "somaplan/core/errors.h"
#include "somaplan/input/read_text.h"
#include "somaplan/plan/plan_json.h"

namespace {

using namespace somaplan;

struct CheckOptions {
  std::string path;
  bool json = false;
};

nlohmann::json read_json(const std::string& path) {
  const std::string text = read_text_or_throw(path, "the plan file");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw somaplan::InputError("bad_json", path, e.what());
  }
}

int run_check(const CheckOptions& o) {
  const std::string& path = o.path;
  const bool as_json = o.json;
  const nlohmann::json doc = read_json(path);
  if (!doc.is_array()) {
    const Plan plan = plan_from_json(doc);  // InputError: main prints it, exit 2
    const std::optional<Violation> verdict = check_plan(plan);
    if (as_json)
      std::printf("%s\n", verdict_to_json(verdict).dump(2).c_str());
    else
      std::printf("%s\n", verdict ? to_string(*verdict).c_str() : "OK");
    return verdict ? 1 : 0;
  }
  // An array of plans (somaplan plan --best K --json): one verdict per plan.
  if (doc.empty()) throw InputError("no_plans", path, "the array holds no plans");
  std::vector<Plan> plans;
  for (size_t i = 0; i < doc.size(); ++i) {
    try {
      plans.push_back(plan_from_json(doc[i]));
    } catch (const InputError& e) {
      const std::string at = "[" + std::to_string(i) + "]";
      throw InputError(e.code(), e.where().empty() ? at : at + "." + e.where(),
                       std::string(e.what()).substr(e.where().empty() ? 0 : e.where().size() + 2));
    }
  }
  bool all_ok = true;
  nlohmann::json verdicts = nlohmann::json::array();
  for (size_t i = 0; i < plans.size(); ++i) {
    const std::optional<Violation> verdict = check_plan(plans[i]);
    all_ok = all_ok && !verdict;
    if (as_json)
      verdicts.push_back(verdict_to_json(verdict));
    else
      std::printf("[%zu] %s\n", i, verdict ? to_string(*verdict).c_str() : "OK");
  }
  if (as_json) std::printf("%s\n", verdicts.dump(2).c_str());
  return all_ok ? 0 : 1;
}

}  // namespace

somaplan::cli::Run somaplan::cli::check_command(CLI::App& cmd) {
  auto o = std::make_shared<CheckOptions>();
  cmd.footer(
      "Replays the plan against RULES.md and prints OK (exit 0) or the first broken rule (exit "
      "1).\n"
      "PLAN.json may hold an array of plans (one verdict line each, exit 1 if any is refused).\n"
      "A malformed plan is an input error (exit 2).");
  cmd.add_option("PLAN.json", o->path, "the plan, or - for standard input")->required();
  cmd.add_flag("--json", o->json,
               "print the verdict as JSON: {\"ok\": true} or {\"ok\": false, \"violation\": ...}");
  return [o] { return run_check(*o); };
}
