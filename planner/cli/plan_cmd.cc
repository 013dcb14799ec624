// somaplan plan: the best assembly plan for a shape, checked by check_plan before it is shown.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "assembly_args.h"
#include "commands.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/val2/val2.h"

namespace somaplan::cli {

namespace {

struct PlanCommandOptions {
  AssemblyOptions problem;
  PlanOptions plan;
  bool json = false, val2_text = false;
  std::string val2_path;
};

std::string cells_text(const Cells& cells) {
  std::string s;
  for (const Cell& c : cells) s += to_string(c);
  return s;
}

std::string grasp_text(const Grasp& g) {
  return to_string(g.cubie) + " axis " + to_string(g.axis);
}

void print_plan(const Plan& plan, int rank) {
  std::printf("plan %d: %d manipulations, %d pushes, from solution %llu; centre %s\n", rank,
              plan.stats.manipulations, plan.stats.pushes,
              static_cast<unsigned long long>(plan.stats.solution_index),
              to_string(plan.centre).c_str());
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    const Step& s = plan.steps[i];
    std::printf("%zu. %s from %s: %s %s at %s\n", i + 1, s.part.c_str(), s.location.c_str(),
                s.acquisition == Acquisition::get ? "get" : "pick", cells_text(s.presented).c_str(),
                grasp_text(s.acquire_grasp).c_str());
    if (s.manipulations.empty()) std::printf("   no regrasp\n");
    for (const Manipulation& m : s.manipulations) {
      std::printf("   regrasp: put down tilt %+d held at %s as %s; get tilt %+d at %s\n",
                  m.put_tilt, grasp_text(m.put_grasp).c_str(), cells_text(m.table).c_str(),
                  m.get_tilt, grasp_text(m.get_grasp).c_str());
    }
    std::printf("   put %s gripped at %s", cells_text(s.final_cells).c_str(),
                grasp_text(s.put_grasp).c_str());
    if (s.push)
      std::printf(", displaced %+d along %s to %s and pushed", s.push->direction,
                  to_string(s.push->axis), cells_text(s.push->displaced).c_str());
    std::printf("\n   pads x %d, y %d\n", s.pad_x, s.pad_y);
  }
}

int run_plan(const PlanCommandOptions& o) {
  const AssemblyProblem problem = load_assembly_problem(o.problem);
  const PlanOptions& options = o.plan;
  const bool json = o.json;
  PlanResult r =
      plan_assembly(problem.target, problem.parts, problem.layout, problem.robot, options, nullptr);
  if (r.plans_rejected)
    std::fprintf(stderr, "somaplan plan: %llu plan(s) refused by the checker: %s\n",
                 static_cast<unsigned long long>(r.plans_rejected), r.last_rejection.c_str());
  if (r.plans.empty()) {
    std::fprintf(stderr, "somaplan plan: no plan (%s) after %llu solutions\n",
                 r.status == PlanStatus::bored       ? "bored"
                 : r.status == PlanStatus::cancelled ? "cancelled"
                                                     : "none exists",
                 static_cast<unsigned long long>(r.solutions_examined));
    return 1;
  }
  // Every plan shown has passed the checker; say so again here, at the boundary.
  for (const Plan& p : r.plans) {
    if (auto v = check_plan(p)) {
      std::fprintf(stderr, "somaplan plan: internal error: %s\n", to_string(*v).c_str());
      return 3;
    }
  }
  if (!o.val2_path.empty()) {
    write_val2_file(r.plans[0], r.plans[0].robot, o.val2_path, /*module=*/!o.val2_text);
  }
  if (json) {
    if (r.plans.size() == 1 && options.best_k == 1) {
      std::cout << plan_to_json(r.plans[0]).dump(2) << "\n";
    } else {
      nlohmann::json all = nlohmann::json::array();
      for (const Plan& p : r.plans) all.push_back(plan_to_json(p));
      std::cout << all.dump(2) << "\n";
    }
    return 0;
  }
  for (size_t i = 0; i < r.plans.size(); ++i) print_plan(r.plans[i], static_cast<int>(i + 1));
  std::printf("examined %llu solutions in %.3f s (checked by check_plan)\n",
              static_cast<unsigned long long>(r.solutions_examined), r.seconds);
  return 0;
}

}  // namespace

Run plan_command(CLI::App& cmd) {
  auto o = std::make_shared<PlanCommandOptions>();
  add_assembly_options(cmd, o->problem);
  cmd.add_option("--best", o->plan.best_k, "the K best plans")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd.add_flag("--first", o->plan.first_found, "stop at the first plan found instead of the best");
  cmd.add_flag("--no-boredom{false}", o->plan.boredom,
               "complete search: no per-solution budget, no job deadline");
  cmd.add_flag("--json", o->json,
               "the plan JSON (docs/plan-format.md); with --best K > 1, an array");
  CLI::Option* val2 = cmd.add_option(
      "--val2", o->val2_path, "also write the best plan's VAL II module (docs/val2.md) to F");
  cmd.add_flag("--text", o->val2_text, "with --val2: plain text instead of the .V2 module form")
      ->needs(val2);
  return [o] { return run_plan(*o); };
}

}  // namespace somaplan::cli
