// The robot model and the work cell: every setting set once, with RULES.md's defaults.
//
// One parameter, one place: the cubit, the pad, the grip depth, the finger spring-out and the
// drop allowance are defined here and nowhere else; the VAL II program receives them once in
// sinit. Boredom budgets live here too because they are properties of how long the lab will
// wait, not of the geometry.
#pragma once

#include <string>
#include <vector>

#include "somaplan/geometry/geometry.h"
#include "somaplan/geometry/parts.h"

namespace somaplan {

struct RobotSettings {
  double cubit_mm = 25.4;            // RULES.md 1: edge of one cubie
  double pad_cubits = 0.125;         // RULES.md 7: one spacing pad, in cubits
  double grip_depth_cubits = 0.5;    // how far the fingers reach down over a cubie
  double finger_spring_cubits = 0.2; // finger spring-out on opening
  double drop_cubits = 0.1;          // vertical allowance on put-down
  int max_manipulations = 2;         // RULES.md 5: regrasps per part
  bool allow_last_push = true;       // RULES.md 4: the last part may be pushed in sideways
  bool allow_tilt = true;            // RULES.md 5: the wrist can tilt +-90 about the finger axis
  int wrist_roll_min_deg = -270;     // the wrist's roll range (joint 4 of the Adept), degrees
  int wrist_roll_max_deg = 270;
  double solution_budget_s = 10.0;   // RULES.md 8: boredom, per general solution
  double job_deadline_s = 600.0;     // RULES.md 8: a job's own deadline
};

// How one part is presented: its pristine pose at a taught location (RULES.md 2).
struct Presentation {
  std::string part;      // part name
  std::string location;  // taught location name, e.g. "b1"
  Cells cells;           // resting on z = 0 in the location's frame
};

// One presentation per part, in any order.
using Layout = std::vector<Presentation>;

// RULES.md section 2: the default presentations. For the Soma set, the table of section 2 with
// locations b1..b7; for other sets a stable pose with an isolated cubie up where one exists,
// else a stable pose of more than one layer with the fewest cubies in its top layer, at
// locations b1..bN in part-set order. Throws InputError if a part has no stable pose.
Layout default_layout(const PartSet& parts);

// Throws InputError naming the part when a presentation is missing, duplicated, not congruent
// to its part, not resting on z = 0, or unstable (RULES.md 6).
void validate_layout(const Layout& layout, const PartSet& parts);

// RULES.md 6: centre of the cubie centres strictly inside the convex hull of the bottom layer's
// squares, seen from above. cells must rest on z = 0.
bool stable_on_table(const Cells& cells);

}  // namespace somaplan
