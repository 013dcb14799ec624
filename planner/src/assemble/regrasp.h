// Regrasp planning (RULES.md 3 and 5), decided once per part and job.
//
// Regrasping happens on the regrasp table, away from the assemblage, so what a part can be
// brought into depends only on its presentation and the robot. A *held pose* is the part's cells
// in the gripper's frame: the gripped cubie at the origin, the finger axis x, the approach
// downward, known up to a turn about the vertical (free, RULES.md 5) and the 180 degree turn
// that swaps the fingers (alike for planning). Working with cell sets gives the part's
// equivalent rotations for free: two rotations that give the same cells give the same pose.
//
// build_regrasp() runs a breadth-first search over held poses: level 0 are the poses the
// acquisition leaves (get: both finger axes at an isolated up cubie; pick: any valid downward
// grasp), level k those first reached with k manipulations (put-down with tilt, get with tilt).
// Then, for every orientation of the part and every put grasp (g, a) of it, the level of the
// pose "this orientation held at (g, a)", or unreachable.
#pragma once

#include <map>
#include <vector>

#include "somaplan/geometry/geometry.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/plan/plan.h"
#include "somaplan/geometry/robot.h"

namespace somaplan::detail {

// The canonical held pose of cells held at cubie g with finger axis axis (0 x, 1 y).
Cells held_pose(const Cells& cells, Cell g, int axis);

// One node of the regrasp search.
struct HeldNode {
  Cells pose;         // canonical held pose
  int level = 0;      // manipulations from the acquisition
  int parent = -1;    // node this one was reached from (-1 at level 0)
  Manipulation step;  // how it was reached from parent (level > 0)
  Grasp acquire;      // level 0: the acquisition grasp, presentation frame
};

// A downward put grasp of an orientation, with the cost of reaching it.
struct OrientedGrasp {
  Cell cubie;     // in the orientation's normalized cells
  int axis = 0;   // 0 x, 1 y
  int node = -1;  // HeldNode index; -1: no sequence of manipulations reaches it
  int cost = -1;  // that node's level, or -1
};

struct PartRegrasp {
  Acquisition acquisition = Acquisition::get;
  std::vector<HeldNode> nodes;
  std::map<Cells, int> index;                      // pose -> node
  std::vector<Orientation> orientations;           // orientations(part.cells)
  std::vector<std::vector<OrientedGrasp>> grasps;  // per orientation
  std::vector<bool> reachable;                     // per orientation: some grasp reachable
  uint64_t put_downs_tried = 0, gets_tried = 0;    // the search's own work
};

// The whole search for one part. presented must have passed validate_layout. Throws InputError
// when the presentation allows no acquisition grasp at all.
PartRegrasp build_regrasp(const Part& part, const Presentation& presented,
                          const RobotSettings& robot);

// The manipulations leading to node, in order (empty at level 0), and the acquisition grasp.
std::vector<Manipulation> manipulations_to(const PartRegrasp& r, int node, Grasp* acquire);

// Whether a top-layer cubie has both finger axes free (RULES.md 3: the get's isolated up cubie).
bool allows_get(const Cells& presented);

}  // namespace somaplan::detail
