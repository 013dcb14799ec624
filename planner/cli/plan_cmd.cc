// somaplan plan: the best assembly plan for a shape, checked by check_plan before it is shown.
#include <cstdio>
#include <iostream>
#include <string>

#include "assembly_args.h"
#include "commands.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/core/options.h"
#include "somaplan/plan/plan_json.h"
#include "somaplan/val2/val2.h"

namespace somaplan::cli {

namespace {

const char* kPlanUsage =
    "usage: somaplan plan --shape NAME|--shape-file F [--parts NAME|--parts-file F]\n"
    "                     [--layout F] [--robot F] [--best K] [--first] [--no-boredom] [--json]\n"
    "                     [--val2 F [--text]]\n"
    "  --best K      the K best plans (default 1)\n"
    "  --first       stop at the first plan found instead of the best\n"
    "  --no-boredom  complete search: no per-solution budget, no job deadline\n"
    "  --json        the plan JSON (docs/plan-format.md); with --best K > 1, an array\n"
    "  --val2 F      also write the best plan's VAL II module (docs/val2.md) to F\n"
    "  --text        with --val2: plain text instead of the .V2 module form\n";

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

}  // namespace

int plan_command(const Args& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::fputs(kPlanUsage, stdout);
      return 0;
    }
  }
  AssemblyProblem problem;
  std::vector<std::string> rest = parse_assembly_problem(args, &problem);
  PlanOptions options;
  bool json = false, val2_text = false;
  std::string val2_path;
  for (size_t i = 0; i < rest.size(); ++i) {
    const std::string& a = rest[i];
    if (a == "--json")
      json = true;
    else if (a == "--no-boredom")
      options.boredom = false;
    else if (a == "--first")
      options.first_found = true;
    else if (a == "--text")
      val2_text = true;
    else if (a == "--val2") {
      if (i + 1 >= rest.size()) throw InputError("usage", "--val2", "--val2 needs a file name");
      val2_path = rest[++i];
    } else if (a == "--best") {
      if (i + 1 >= rest.size()) throw InputError("usage", "--best", "--best needs a number");
      const int k = static_cast<int>(parse_integer_option(a, rest[++i], 1, 1000));
      options.best_k = k;
    } else {
      std::fputs(kPlanUsage, stderr);
      throw InputError("usage", a, "unknown option '" + a + "'");
    }
  }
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
  if (!val2_path.empty()) {
    write_val2_file(r.plans[0], r.plans[0].robot, val2_path, /*module=*/!val2_text);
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

}  // namespace somaplan::cli
