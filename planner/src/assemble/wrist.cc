// resolve_wrist: a shortest path over each step's grips, a few candidate rolls per grip.
#include "somaplan/assemble/wrist.h"

#include <algorithm>
#include <climits>
#include <cstdlib>

namespace somaplan {

namespace {

int mod360(int a) {
  return ((a % 360) + 360) % 360;
}

Cells relative(const Cells& cells, Cell origin) {
  Cells out;
  out.reserve(cells.size());
  for (Cell c : cells) out.push_back(c - origin);
  return sorted(std::move(out));
}

Rotation tilt_rotation(FingerAxis axis, int tilt_deg) {
  return axis_turn(static_cast<int>(axis), tilt_deg / 90);
}

FingerAxis other(FingerAxis a) {
  return a == FingerAxis::x ? FingerAxis::y : FingerAxis::x;
}

const char* name(FingerAxis a) {
  return a == FingerAxis::x ? "x" : "y";
}

// One grip of a step's journey, in the order the robot makes it. Its name (for errors) is made
// only when an error needs it: resolve_wrist runs for every plan the planner accepts.
enum class GripKind { pat_y, pat_x, first, acquire, put_down, table_get, put };

struct Grip {
  FingerAxis axis;
  GripKind kind;
  int manipulation = -1;   // put_down, table_get: index into Step.manipulations
  bool carried = false;    // reached from the previous grip holding the part
  std::vector<int> turns;  // allowed turns (mod 360) of the carry into this grip
  std::vector<int> rolls;  // candidate rolls within range
};

Grip make_grip(FingerAxis axis, GripKind kind, int manipulation = -1, std::vector<int> carry = {},
               bool carried = false) {
  Grip g{axis, kind, manipulation, carried, std::move(carry), {}};
  return g;
}

std::string table_name(int j) {
  return "the regrasp table (manipulation " + std::to_string(j + 1) + ")";
}

std::string motion_name(const Step& step, const Grip& g) {
  const std::string at = " at " + step.location;
  switch (g.kind) {
    case GripKind::pat_y:
      return "pat along y" + at;
    case GripKind::pat_x:
      return "pat along x" + at;
    case GripKind::first:
      return "first grasp of the get" + at;
    case GripKind::acquire:
      return "acquisition" + at;
    case GripKind::put_down:
      return "put-down on " + table_name(g.manipulation);
    case GripKind::table_get:
      return "get from " + table_name(g.manipulation);
    case GripKind::put:
      return "put into the assembly";
  }
  return "?";
}

// The carry that ends at g (g.carried).
std::string carry_name(const Step& step, const Grip& g) {
  const int before = g.kind == GripKind::put ? static_cast<int>(step.manipulations.size()) - 1
                                             : g.manipulation - 1;
  const std::string from = before < 0 ? step.location : table_name(before);
  const std::string to =
      g.kind == GripKind::put ? std::string("the assembly") : table_name(g.manipulation);
  return "carry from " + from + " to " + to;
}

std::vector<int> candidate_rolls(FingerAxis axis, const RobotSettings& robot) {
  std::vector<int> out;
  const int base = axis == FingerAxis::x ? 0 : 90;
  for (int k = -4; k <= 4; ++k) {
    const int r = base + 180 * k;
    if (r >= robot.wrist_roll_min_deg && r <= robot.wrist_roll_max_deg) out.push_back(r);
  }
  // Deterministic preference: the smallest turn from the taught reading, positive first.
  std::sort(out.begin(), out.end(), [](int a, int b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) < std::abs(b);
    return a > b;
  });
  return out;
}

bool allowed(const std::vector<int>& turns, int from, int to) {
  return std::find(turns.begin(), turns.end(), mod360(to - from)) != turns.end();
}

std::string list(const std::vector<int>& v) {
  std::string s = "{";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "}";
}

// The step's grips with the poses each carry joins.
std::vector<Grip> grips_of(const Step& step) {
  std::vector<Grip> grips;
  grips.reserve(5 + 2 * step.manipulations.size());
  grips.push_back(make_grip(FingerAxis::y, GripKind::pat_y));
  grips.push_back(make_grip(FingerAxis::x, GripKind::pat_x));
  if (step.acquisition == Acquisition::get)
    grips.push_back(make_grip(other(step.acquire_grasp.axis), GripKind::first));
  grips.push_back(make_grip(step.acquire_grasp.axis, GripKind::acquire));

  HeldPose held{relative(step.presented, step.acquire_grasp.cubie), step.acquire_grasp.axis};
  for (size_t j = 0; j < step.manipulations.size(); ++j) {
    const Manipulation& m = step.manipulations[j];
    const int mj = static_cast<int>(j);
    HeldPose down{
        rotate(relative(m.table, m.put_grasp.cubie), tilt_rotation(m.put_grasp.axis, -m.put_tilt)),
        m.put_grasp.axis};
    grips.push_back(
        make_grip(m.put_grasp.axis, GripKind::put_down, mj, carry_turns(held, down), true));
    grips.push_back(make_grip(m.get_grasp.axis, GripKind::table_get, mj));
    held = {
        rotate(relative(m.table, m.get_grasp.cubie), tilt_rotation(m.get_grasp.axis, -m.get_tilt)),
        m.get_grasp.axis};
  }
  HeldPose put{relative(step.final_cells, step.put_grasp.cubie), step.put_grasp.axis};
  grips.push_back(make_grip(step.put_grasp.axis, GripKind::put, -1, carry_turns(held, put), true));
  return grips;
}

WristError error_at(const Plan& plan, int step, std::string motion, std::string message) {
  return {step, plan.steps[step].part, std::move(motion), std::move(message)};
}

std::string range_text(const RobotSettings& robot) {
  return std::to_string(robot.wrist_roll_min_deg) + ".." +
         std::to_string(robot.wrist_roll_max_deg) + " degrees";
}

}  // namespace

Rotation roll_rotation(int roll) {
  return axis_turn(2, (mod360(roll) / 90));
}

FingerAxis roll_axis(int roll) {
  return mod360(roll) % 180 == 0 ? FingerAxis::x : FingerAxis::y;
}

int roll_sign(int roll) {
  return mod360(roll) < 180 ? 1 : -1;
}

Cell roll_finger_vector(int roll) {
  return roll_rotation(roll).apply({1, 0, 0});
}

std::vector<int> carry_turns(const HeldPose& from, const HeldPose& to) {
  std::vector<int> turns;
  if (from.cells.size() != to.cells.size()) return turns;
  for (int k = 0; k < 4; ++k) {
    const Rotation r = axis_turn(2, k);
    const Cell a = r.apply(from.axis == FingerAxis::x ? Cell{1, 0, 0} : Cell{0, 1, 0});
    const bool axis_ok = to.axis == FingerAxis::x ? (a.x != 0) : (a.y != 0);
    if (axis_ok && rotate(from.cells, r) == to.cells) turns.push_back(90 * k);
  }
  return turns;
}

std::string to_string(const WristError& e) {
  std::string s = "step " + std::to_string(e.step);
  if (!e.part.empty()) s += " (" + e.part + ")";
  return s + ": " + e.motion + ": " + e.message;
}

WristResult resolve_wrist(const Plan& plan, const RobotSettings& robot) {
  WristResult result;
  for (int s = 0; s < static_cast<int>(plan.steps.size()); ++s) {
    const Step& step = plan.steps[s];
    std::vector<Grip> grips = grips_of(step);
    for (Grip& g : grips) {
      g.rolls = candidate_rolls(g.axis, robot);
      if (g.rolls.empty()) {
        result.error =
            error_at(plan, s, motion_name(step, g),
                     std::string("no roll within the wrist's range ") + range_text(robot) +
                         " closes the fingers along " + name(g.axis));
        return result;
      }
    }
    // Each carry on its own first, so that the error names the motion that cannot be made.
    for (size_t i = 1; i < grips.size(); ++i) {
      const Grip& g = grips[i];
      if (!g.carried) continue;
      if (g.turns.empty()) {
        result.error = error_at(plan, s, carry_name(step, g),
                                "the plan's poses do not chain: no turn about the vertical "
                                "maps the held part and its finger axis onto the next pose");
        return result;
      }
      bool any = false;
      for (int a : grips[i - 1].rolls)
        for (int b : g.rolls) any = any || allowed(g.turns, a, b);
      if (!any) {
        result.error = error_at(
            plan, s, carry_name(step, g),
            "the part must turn by " + list(g.turns) + " degrees (mod 360) about the vertical; " +
                "no pair of grip rolls within the wrist's range " + range_text(robot) +
                " does it (start rolls " + list(grips[i - 1].rolls) + ", end rolls " +
                list(g.rolls) + ")");
        return result;
      }
    }
    // Shortest path: the wrist starts and ends at roll 0 (park); cost is total degrees turned.
    std::vector<std::vector<int>> cost(grips.size()), back(grips.size());
    for (size_t i = 0; i < grips.size(); ++i) {
      cost[i].assign(grips[i].rolls.size(), INT_MAX);
      back[i].assign(grips[i].rolls.size(), -1);
      for (size_t c = 0; c < grips[i].rolls.size(); ++c) {
        const int r = grips[i].rolls[c];
        if (i == 0) {
          cost[i][c] = std::abs(r);
          continue;
        }
        for (size_t p = 0; p < grips[i - 1].rolls.size(); ++p) {
          const int q = grips[i - 1].rolls[p];
          if (cost[i - 1][p] == INT_MAX) continue;
          if (grips[i].carried && !allowed(grips[i].turns, q, r)) continue;
          const int total = cost[i - 1][p] + std::abs(r - q);
          if (total < cost[i][c]) {
            cost[i][c] = total;
            back[i][c] = static_cast<int>(p);
          }
        }
      }
    }
    const size_t last = grips.size() - 1;
    int best = -1;
    for (size_t c = 0; c < grips[last].rolls.size(); ++c) {
      if (cost[last][c] == INT_MAX) continue;
      const long total = static_cast<long>(cost[last][c]) + std::abs(grips[last].rolls[c]);
      if (best < 0 ||
          total < static_cast<long>(cost[last][best]) + std::abs(grips[last].rolls[best]))
        best = static_cast<int>(c);
    }
    if (best < 0) {  // unreachable when every carry is feasible on its own; kept as a guard
      result.error =
          error_at(plan, s, carry_name(step, grips[last]), "no sequence of rolls fits the range");
      return result;
    }
    std::vector<int> rolls(grips.size());
    for (int i = static_cast<int>(last), c = best; i >= 0; --i) {
      rolls[i] = grips[i].rolls[c];
      c = back[i][c];
    }
    StepRolls out;
    size_t i = 0;
    out.pat_y_roll = rolls[i++];
    out.pat_x_roll = rolls[i++];
    if (step.acquisition == Acquisition::get) out.first_roll = rolls[i++];
    out.acquire_roll = rolls[i++];
    if (step.acquisition != Acquisition::get) out.first_roll = out.acquire_roll;
    for (size_t j = 0; j < step.manipulations.size(); ++j) {
      ManipulationRolls m;
      m.put_roll = rolls[i++];
      m.get_roll = rolls[i++];
      out.manipulations.push_back(m);
    }
    out.put_roll = rolls[i++];
    result.plan.steps.push_back(std::move(out));
  }
  return result;
}

std::optional<WristError> check_wrist(const Plan& plan, const WristPlan& wrist,
                                      const RobotSettings& robot) {
  if (wrist.steps.size() != plan.steps.size())
    return WristError{-1, "", "the wrist plan",
                      "has " + std::to_string(wrist.steps.size()) + " steps, the plan " +
                          std::to_string(plan.steps.size())};
  for (int s = 0; s < static_cast<int>(plan.steps.size()); ++s) {
    const Step& step = plan.steps[s];
    const StepRolls& w = wrist.steps[s];
    if (w.manipulations.size() != step.manipulations.size())
      return error_at(plan, s, "the wrist plan", "has the wrong number of manipulations");
    std::vector<Grip> grips = grips_of(step);
    std::vector<int> rolls = {w.pat_y_roll, w.pat_x_roll};
    if (step.acquisition == Acquisition::get) rolls.push_back(w.first_roll);
    rolls.push_back(w.acquire_roll);
    for (const ManipulationRolls& m : w.manipulations) {
      rolls.push_back(m.put_roll);
      rolls.push_back(m.get_roll);
    }
    rolls.push_back(w.put_roll);
    for (size_t i = 0; i < grips.size(); ++i) {
      const int r = rolls[i];
      if (r % 90 != 0)
        return error_at(plan, s, motion_name(step, grips[i]),
                        "roll " + std::to_string(r) + " is not a multiple of 90");
      if (r < robot.wrist_roll_min_deg || r > robot.wrist_roll_max_deg)
        return error_at(
            plan, s, motion_name(step, grips[i]),
            "roll " + std::to_string(r) + " is outside the wrist's range " + range_text(robot));
      if (roll_axis(r) != grips[i].axis)
        return error_at(plan, s, motion_name(step, grips[i]),
                        "roll " + std::to_string(r) + " closes the fingers along " +
                            name(roll_axis(r)) + ", the plan's grasp along " + name(grips[i].axis));
      if (grips[i].carried && !allowed(grips[i].turns, rolls[i - 1], r))
        return error_at(plan, s, carry_name(step, grips[i]),
                        "the wrist turns " + std::to_string(r - rolls[i - 1]) +
                            " degrees; the part must turn by one of " + list(grips[i].turns) +
                            " (mod 360)");
    }
  }
  return std::nullopt;
}

}  // namespace somaplan
