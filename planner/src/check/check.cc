// The plan checker's replay (check.h): the assemblage grows step by step and every rule is
// tested in the order the robot meets it.
//
// Before the steps: 1 target, 1 part set, 2 centre, 9 default robot (when the plan claims it).
// Order within a step: 1 parts (the part exists, enters once), 2 location, 2 presented,
// 9 default presentations (when the plan claims them), 6 stable
// (presented), 3 acquisition, 5 count, each manipulation (5 tilt, 5.1 table, 6 stable, 5.1
// bottom, 5.2 ...), 1 congruent, 5 chain, 1 cover, 4.1 path, 4.2 support, then either the push
// (4 push ...) or 4.3 fingers and 4.4 clearance. After the last step: 1 parts (every part
// entered), 1 cover (every cubicle filled), 7 cycle, 7 pads.
//
// 4.1 path never fires on its own in this order: a cubicle of A above a cubie of P means some
// part of A was put over a gap, which 4.2 support refused at that part's step. It is tested
// anyway, because the rule is stated independently and the check is cheap. The same argument
// makes "4 push path" unreachable (the displaced cells are free of A, so a cubicle of A above
// them stood over a gap), and once 5 chain holds the put grasp is in the top layer (every held
// pose grips a top cubie).
#include "somaplan/check/check.h"

#include "check_rules.h"
#include "somaplan/plan/plan_json.h"

namespace somaplan {
namespace {

std::optional<Violation> at(std::optional<Violation> v, int step, const std::string& part) {
  if (v) {
    v->step = step;
    v->part = part;
  }
  return v;
}

}  // namespace

std::optional<Violation> check_plan(const Plan& plan) {
  using namespace check;
  if (auto v = rule1_target(plan.target)) return at(v, -1, "");
  if (auto v = rule1_part_set(plan.parts, plan.target)) return at(v, -1, "");
  if (auto v = rule2_centre(plan.target, plan.centre)) return at(v, -1, "");
  if (plan.origin.robot == Origin::defaults)
    if (auto v = rule9_default_robot(plan.robot)) return at(v, -1, "");

  Assemblage assemblage(plan.target.cells, plan.parts);
  std::vector<int> entered(plan.parts.size(), -1);  // step at which each part entered
  Held held;
  Cells sa, sb;
  const int steps = static_cast<int>(plan.steps.size());
  for (int i = 0; i < steps; ++i) {
    const Step& s = plan.steps[i];
    auto fail = [&](std::optional<Violation> v) { return at(std::move(v), i, s.part); };

    // RULES.md 1/9: one step per part of the set.
    int p = -1;
    for (size_t k = 0; k < plan.parts.size(); ++k)
      if (plan.parts[k].name == s.part) p = static_cast<int>(k);
    if (p < 0) return fail(broken("1 parts", "part " + s.part + " is not in the part set"));
    if (entered[p] >= 0)
      return fail(broken(
          "1 parts", "part " + s.part + " already entered at step " + std::to_string(entered[p])));
    const Part& part = plan.parts[p];

    // RULES.md 2: each part at its own location.
    for (int j = 0; j < i; ++j)
      if (plan.steps[j].location == s.location)
        return fail(broken("2 location", "location " + s.location + " is also " +
                                             plan.steps[j].part + "'s (step " + std::to_string(j) +
                                             ")"));
    if (auto v = rule2_presented(part, s.presented, sa, sb)) return fail(v);
    if (plan.origin.presentations == Origin::defaults)
      if (auto v = rule9_default_presentation(plan.parts, part, s.location, s.presented))
        return fail(v);
    if (auto v = rule6_stable(s.presented, "the presented pose")) return fail(v);
    if (auto v = rule3_acquisition(s.presented, s.acquisition, s.acquire_grasp)) return fail(v);

    // RULES.md 5: the regrasps, carrying the held pose along.
    hold(s.presented, s.acquire_grasp, held);
    if (auto v = rule5_count(s, plan.robot)) return fail(v);
    for (size_t m = 0; m < s.manipulations.size(); ++m)
      if (auto v =
              rule5_manipulation(s.manipulations[m], static_cast<int>(m), plan.robot, held, sa, sb))
        return fail(v);

    // RULES.md 1, 5 and 4: the put.
    if (auto v = rule1_final_congruent(part, s.final_cells, sa, sb)) return fail(v);
    if (auto v = rule5_put_reachable(held, s.final_cells, s.put_grasp, sa, sb)) return fail(v);
    if (auto v = rule1_cover(s.final_cells, assemblage)) return fail(v);
    if (auto v = rule4_1_path(s.final_cells, assemblage)) return fail(v);
    if (auto v = rule4_2_support(s.final_cells, assemblage)) return fail(v);
    if (s.push) {
      if (auto v = rule4_push(s, i == steps - 1, plan.robot, assemblage)) return fail(v);
    } else {
      if (auto v = rule4_3_fingers(s.final_cells, s.put_grasp, assemblage)) return fail(v);
      if (auto v = rule4_4_clearance(s.put_grasp, assemblage)) return fail(v);
    }
    assemblage.add(s.final_cells, p);
    entered[p] = i;
  }

  for (size_t k = 0; k < plan.parts.size(); ++k)
    if (entered[k] < 0)
      return at(broken("1 parts", "part " + plan.parts[k].name + " never enters the assembly"), -1,
                plan.parts[k].name);
  for (Cell c : plan.target.cells)
    if (!assemblage.occupied(c))
      return at(broken("1 cover", "cubicle " + to_string(c) + " of the target is not filled", {c}),
                -1, "");

  // RULES.md 7: the pads, recomputed from the final cells.
  std::vector<const Cells*> finals;
  std::vector<std::string> names;
  for (const Step& s : plan.steps) {
    finals.push_back(&s.final_cells);
    names.push_back(s.part);
  }
  std::vector<std::pair<int, int>> offsets;
  if (auto v = rule7_pad_offsets(finals, names, offsets)) return at(v, -1, "");
  for (int i = 0; i < steps; ++i) {
    const Step& s = plan.steps[i];
    if (s.pad_x == offsets[i].first && s.pad_y == offsets[i].second) continue;
    return at(
        broken("7 pads", "pad offsets (" + std::to_string(s.pad_x) + "," + std::to_string(s.pad_y) +
                             ") but the rule gives (" + std::to_string(offsets[i].first) + "," +
                             std::to_string(offsets[i].second) + ")"),
        i, s.part);
  }
  return std::nullopt;
}

std::string to_string(const Violation& v) {
  std::string out = "rule ";
  const size_t space = v.rule.find(' ');
  if (space == std::string::npos)
    out += v.rule;
  else
    out += v.rule.substr(0, space) + " (" + v.rule.substr(space + 1) + ")";
  out += ": ";
  if (v.step >= 0) out += "step " + std::to_string(v.step) + " (" + v.part + "): ";
  return out + v.message;
}

nlohmann::json violation_to_json(const Violation& v) {
  nlohmann::json cells = nlohmann::json::array();
  for (Cell c : v.cells) cells.push_back({c.x, c.y, c.z});
  return {{"rule", v.rule},
          {"step", v.step},
          {"part", v.part},
          {"message", v.message},
          {"cells", std::move(cells)}};
}

nlohmann::json verdict_to_json(const std::optional<Violation>& v) {
  if (!v) return {{"ok", true}};
  return {{"ok", false}, {"violation", violation_to_json(*v)}, {"text", to_string(*v)}};
}

}  // namespace somaplan
