// somaplan advise: a layout of the parts under which the figure is assemblable (advise.h).
//
// Contract (docs/advice.md): on stdout the layout, with --json exactly the form `somaplan plan
// --layout F` and the job API's "layout" accept (plan_json.h layout_to_json), exit 0; exit 1
// when no layout makes the figure assemblable (or the search was bored), the reason on stderr;
// exit 2 for bad input.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "assembly_args.h"
#include "commands.h"
#include "somaplan/advise/advise.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/check/check.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan::cli {

namespace {

struct AdviseCommandOptions {
  AssemblyOptions problem;
  AdviceOptions advice;
  bool json = false;
};

// The pose as a small layered drawing: one row per y (far side first), layers side by side,
// bottom layer first (the layered text format, laid out horizontally).
std::vector<std::string> drawing(const Cells& cells) {
  const Box b = bounding_box(cells);
  std::vector<std::string> rows;
  for (int y = b.max.y; y >= b.min.y; --y) {
    std::string row;
    for (int z = b.min.z; z <= b.max.z; ++z) {
      if (z > b.min.z) row += "  ";
      for (int x = b.min.x; x <= b.max.x; ++x)
        row += std::binary_search(cells.begin(), cells.end(), Cell{x, y, z}) ? '#' : '.';
    }
    rows.push_back(row);
  }
  return rows;
}

void print_table(const Advice& a, const PoseTables& t, const PlanResult& planned) {
  std::printf("%-8s %-8s %-6s %-8s %-13s %s\n", "part", "location", "acq", "pose", "manipulations",
              "drawing (layers bottom first, far row first)");
  for (const PartPoses& pp : t.poses) {
    const Presentation* pr = nullptr;
    for (const Presentation& p : a.layout)
      if (p.part == pp.part) pr = &p;
    const Cells cells = sorted(pr->cells);
    int pose = 0;
    for (size_t i = 0; i < pp.poses.size(); ++i)
      if (sorted(pp.poses[i]) == cells) pose = static_cast<int>(i);
    const bool moved = pose != pp.default_pose;
    std::string manips = "-";
    if (!planned.plans.empty())
      for (const Step& s : planned.plans[0].steps)
        if (s.part == pp.part) manips = std::to_string(s.manipulations.size());
    const std::vector<std::string> rows = drawing(cells);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (r == 0)
        std::printf("%-8s %-8s %-6s %-8s %-13s %s\n", pp.part.c_str(), pr->location.c_str(),
                    pp.acquisitions[pose] == Acquisition::get ? "get" : "pick",
                    moved ? "MOVED" : "default", manips.c_str(), rows[r].c_str());
      else
        std::printf("%-8s %-8s %-6s %-8s %-13s %s\n", "", "", "", "", "", rows[r].c_str());
    }
  }
}

int run_advise(const AdviseCommandOptions& o) {
  const AssemblyProblem problem = load_assembly_problem(o.problem);
  const AdviceOptions& options = o.advice;
  const bool json = o.json;
  const PoseTables tables = build_pose_tables(problem.parts, problem.robot);
  const Advice a = advise(problem.target, tables, options, nullptr);
  if (a.status != AdviceStatus::defaults_work && a.status != AdviceStatus::advised) {
    std::fprintf(stderr, "somaplan advise: %s\n", a.reason.c_str());
    return 1;
  }
  // The layout is only advice once the planner, run on it, has found a checked plan.
  PlanOptions po;
  po.boredom = options.boredom;
  const PlanResult planned =
      plan_assembly(problem.target, problem.parts, a.layout, problem.robot, po, nullptr);
  if (planned.plans.empty()) {
    std::fprintf(stderr,
                 "somaplan advise: internal error: the planner found no plan with the "
                 "advised layout (%s)\n",
                 planned.last_rejection.c_str());
    return 3;
  }
  if (json) {
    std::cout << layout_to_json(a.layout).dump(2) << "\n";
    return 0;
  }
  print_table(a, tables, planned);
  const Plan& best = planned.plans[0];
  std::printf(
      "%s\nbest plan: %d manipulations, %d pushes (solution %llu); advice %.3f s, %llu "
      "solutions examined\n",
      a.reason.c_str(), best.stats.manipulations, best.stats.pushes,
      static_cast<unsigned long long>(best.stats.solution_index), a.seconds,
      static_cast<unsigned long long>(a.solutions_examined));
  return 0;
}

}  // namespace

Run advise_command(CLI::App& cmd) {
  auto o = std::make_shared<AdviseCommandOptions>();
  add_assembly_options(cmd, o->problem, /*with_layout=*/false);  // advise searches the layouts
  cmd.add_flag("--no-boredom{false}", o->advice.boredom, "complete search: no job deadline");
  cmd.add_flag("--json", o->json,
               "the advised layout as JSON, the form `somaplan plan --layout F` reads");
  return [o] { return run_advise(*o); };
}

}  // namespace somaplan::cli
