// Private to the advice (advise.h): the regrasp tables of every legal presentation of a part,
// and their merge into one table the per-solution relations (ordering.h build_model) are built
// from.
//
// A put grasp of an orientation is a *key* (its index in the merged table, stored as the
// OrientedGrasp's node). cost[key][pose] is the number of manipulations that bring the part
// from that presentation into the key's held pose, or -1. The merged table's own cost is the
// cheapest over every pose, so that the census verdict (ordering.h verdict) run on it says how
// far along the rules a solution gets with the best presentation of every part at once.
#pragma once

#include <cstdint>
#include <vector>

#include "assemble/regrasp.h"
#include "somaplan/advise/advise.h"

namespace somaplan::detail {

struct PartReach {
  std::vector<PartRegrasp> by_pose;       // per pose of PartPoses::poses
  PartRegrasp merged;                     // orientations and put grasps; node = key
  std::vector<std::vector<int8_t>> cost;  // [key][pose]: manipulations, -1 unreachable
};

struct PoseReach {
  std::vector<PartReach> parts;  // part-set order
};

// Every stable pose of the part resting on z = 0, one per class under turns about the
// vertical, in the order of orientations() (RULES.md 2 and 6). Legality of the acquisition is
// the caller's (build_regrasp refuses a pose with no downward grasp).
std::vector<Cells> stable_poses(const Part& part);

// The canonical form of a pose under turns about the vertical: the least of its four turns,
// normalized.
Cells vertical_canonical(const Cells& cells);

}  // namespace somaplan::detail
