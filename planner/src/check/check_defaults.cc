// RULES.md 9: a plan that claims the defaults is held to the defaults of sections 2 and 5.
//
// Written from RULES.md alone (the table of section 2 is copied here from the rules text, not
// taken from the planner's default_layout), with the checker's own geometry.
#include <algorithm>

#include "check_rules.h"

namespace somaplan::check {

namespace {

struct DefaultPresentation {
  const char* part;
  const char* location;
  Cells cells;  // RULES.md 2, the table of default presentations
  Cells shape;  // RULES.md 1, the part's cells
};

// RULES.md 1 (the parts) and 2 (their default presentations and locations).
const std::vector<DefaultPresentation>& soma_defaults() {
  static const std::vector<DefaultPresentation> table = {
      {"vee", "b2", {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
      {"ell",
       "b3",
       {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}},
      {"tee",
       "b5",
       {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}},
      {"zed",
       "b6",
       {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}}},
      {"fork3",
       "b4",
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
      {"left",
       "b1",
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}},
      {"right",
       "b7",
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}},
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}},
  };
  return table;
}

std::string cells_text(const Cells& cells) {
  std::string s;
  for (Cell c : cells) s += to_string(c);
  return s;
}

// Whether a and b are the same pose up to a turn about the vertical and a translation
// (RULES.md 2: "a turn about the vertical changes nothing").
bool same_up_to_vertical_turn(const Cells& a, const Cells& b) {
  if (a.size() != b.size()) return false;
  Cells na, nb, turned;
  normalized(a, na);
  for (int q = 0; q < 4; ++q) {
    const Rotation r = quarter_turn(2, q);
    turned.clear();
    for (Cell c : b) turned.push_back(r.apply(c));
    normalized(turned, nb);
    if (na == nb) return true;
  }
  return false;
}

// RULES.md 3: a cubie of the top layer with both finger axes free of the part.
bool has_isolated_up(const Cells& cells) {
  const int top = max_z(cells);
  for (Cell g : cells) {
    if (g.z != top) continue;
    bool free = true;
    for (Cell d : {Cell{1, 0, 0}, Cell{-1, 0, 0}, Cell{0, 1, 0}, Cell{0, -1, 0}})
      if (contains(cells, g + d)) free = false;
    if (free) return true;
  }
  return false;
}

int top_count(const Cells& cells) {
  const int top = max_z(cells);
  return static_cast<int>(
      std::count_if(cells.begin(), cells.end(), [&](Cell c) { return c.z == top; }));
}

}  // namespace

std::optional<Violation> rule9_default_robot(const RobotSettings& robot) {
  // The defaults RULES.md states: 1 the cubit, 4 the last-part push, 5 tilts and at most 2
  // manipulations per part, 7 the pad of 1/8 cubit.
  std::string wrong;
  if (robot.cubit_mm != 25.4)
    wrong = "cubit_mm " + std::to_string(robot.cubit_mm) + " (default 25.4)";
  else if (robot.pad_cubits != 0.125)
    wrong = "pad_cubits " + std::to_string(robot.pad_cubits) + " (default 0.125)";
  else if (robot.max_manipulations != 2)
    wrong = "max_manipulations " + std::to_string(robot.max_manipulations) + " (default 2)";
  else if (!robot.allow_tilt)
    wrong = "allow_tilt false (default true)";
  else if (!robot.allow_last_push)
    wrong = "allow_last_push false (default true)";
  if (wrong.empty()) return std::nullopt;
  return broken("9 default robot", "the plan claims the default robot, but " + wrong);
}

std::optional<Violation> rule9_default_presentation(const PartSet& parts, const Part& part,
                                                    const std::string& location,
                                                    const Cells& presented) {
  // The Soma set: seven parts with the names of section 1, each congruent to its namesake.
  bool soma = parts.size() == soma_defaults().size();
  Cells sa, sb;
  for (size_t i = 0; soma && i < parts.size(); ++i) {
    auto it = std::find_if(soma_defaults().begin(), soma_defaults().end(),
                           [&](const DefaultPresentation& d) { return parts[i].name == d.part; });
    soma = it != soma_defaults().end() && congruent_to_part(it->shape, parts[i].cells, sa, sb);
  }
  if (soma) {
    const DefaultPresentation& d =
        *std::find_if(soma_defaults().begin(), soma_defaults().end(),
                      [&](const DefaultPresentation& x) { return part.name == x.part; });
    if (location != d.location)
      return broken("9 default presentations", "the plan claims the default presentations, but " +
                                                   part.name + " is at " + location +
                                                   ", not its default location " + d.location);
    if (!same_up_to_vertical_turn(presented, d.cells))
      return broken("9 default presentations",
                    "the plan claims the default presentations, but " + part.name +
                        " is presented as " + cells_text(presented) + ", not as " +
                        cells_text(d.cells) + " (RULES.md 2) turned about the vertical",
                    presented);
    return std::nullopt;
  }
  // Another part set: a stable pose with an isolated cubie up where one exists, else a stable
  // pose of more than one layer with the fewest cubies in its top layer, else any stable pose.
  bool any_isolated = false, any_layered = false;
  int fewest_top = 1 << 20;
  Cells pose, rested;
  for (const Rotation& r : proper_rotations()) {
    pose.clear();
    for (Cell c : part.cells) pose.push_back(r.apply(c));
    normalized(pose, rested);
    if (!stable_resting(rested)) continue;
    if (has_isolated_up(rested)) any_isolated = true;
    if (max_z(rested) > min_z(rested)) {
      any_layered = true;
      fewest_top = std::min(fewest_top, top_count(rested));
    }
  }
  const bool layered = max_z(presented) > min_z(presented);
  if (any_isolated && !has_isolated_up(presented))
    return broken("9 default presentations",
                  "the plan claims the default presentations, but " + part.name +
                      " has a stable pose with an isolated cubie up and is presented without one",
                  presented);
  if (!any_isolated && any_layered && (!layered || top_count(presented) != fewest_top))
    return broken(
        "9 default presentations",
        "the plan claims the default presentations, but " + part.name +
            " is not presented in a stable pose of more than one layer with the fewest (" +
            std::to_string(fewest_top) + ") cubies in its top layer",
        presented);
  return std::nullopt;
}

}  // namespace somaplan::check
