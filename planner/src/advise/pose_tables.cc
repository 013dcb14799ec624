// The target-independent half of the advice: legal presentations and their regrasp reach.
#include <algorithm>
#include <set>
#include <stdexcept>

#include "advise/pose_reach.h"
#include "assemble/ordering.h"
#include "somaplan/core/errors.h"

namespace somaplan {

namespace detail {

Cells vertical_canonical(const Cells& cells) {
  Cells best = normalize(cells);
  for (int k = 1; k < 4; ++k) best = std::min(best, normalize(rotate(cells, axis_turn(2, k))));
  return best;
}

std::vector<Cells> stable_poses(const Part& part) {
  std::vector<Cells> out;
  std::set<Cells> seen;
  for (const Orientation& o : orientations(part.cells)) {
    if (!stable_on_table(o.cells)) continue;  // RULES.md 6
    if (seen.insert(vertical_canonical(o.cells)).second) out.push_back(o.cells);
  }
  return out;
}

namespace {

int top_z(const Cells& cells) {
  int z = cells.front().z;
  for (const Cell& c : cells) z = std::max(z, c.z);
  return z;
}

bool fingers_free(const Cells& cells, Cell g, int axis) {
  const Cell a = axis == 0 ? Cell{1, 0, 0} : Cell{0, 1, 0};
  return !std::binary_search(cells.begin(), cells.end(), g + a) &&
         !std::binary_search(cells.begin(), cells.end(), g - a);
}

// The merged table: every downward put grasp of every orientation (the enumeration of
// build_regrasp), each a key with its cost from every pose; cheapest first within an
// orientation, as the ordering searches expect.
void merge(PartReach& pr, int max_manipulations) {
  const PartRegrasp& first = pr.by_pose.front();
  PartRegrasp& m = pr.merged;
  m.orientations = first.orientations;
  m.grasps.assign(m.orientations.size(), {});
  m.reachable.assign(m.orientations.size(), false);
  for (size_t o = 0; o < m.orientations.size(); ++o) {
    const Cells& cells = m.orientations[o].cells;
    const int top = top_z(cells);
    for (const Cell& g : cells) {
      if (g.z != top) continue;
      for (int a = 0; a < 2; ++a) {
        if (!fingers_free(cells, g, a)) continue;
        const int key = static_cast<int>(pr.cost.size());
        std::vector<int8_t> by_pose(pr.by_pose.size(), -1);
        int cheapest = -1;
        for (size_t i = 0; i < pr.by_pose.size(); ++i) {
          for (const OrientedGrasp& og : pr.by_pose[i].grasps[o]) {
            if (og.cubie != g || og.axis != a) continue;
            if (og.cost >= 0 && og.cost <= max_manipulations) {
              by_pose[i] = static_cast<int8_t>(og.cost);
              if (cheapest < 0 || og.cost < cheapest) cheapest = og.cost;
            }
          }
        }
        pr.cost.push_back(std::move(by_pose));
        m.grasps[o].push_back(OrientedGrasp{g, a, key, cheapest});
        if (cheapest >= 0) m.reachable[o] = true;
      }
    }
    std::stable_sort(
        m.grasps[o].begin(), m.grasps[o].end(), [](const OrientedGrasp& x, const OrientedGrasp& y) {
          auto k = [](const OrientedGrasp& v) { return v.cost < 0 ? 1 << 20 : v.cost; };
          return k(x) < k(y);
        });
  }
}

}  // namespace

}  // namespace detail

PoseTables build_pose_tables(const PartSet& parts, const RobotSettings& robot) {
  using namespace detail;
  const int64_t start = now_ns();
  if (parts.empty()) throw InputError("empty_part_set", "parts", "the part set is empty");
  if (parts.size() > static_cast<size_t>(kMaxOrderParts))
    throw InputError("too_many_parts", "parts",
                     "the advice handles at most " + std::to_string(kMaxOrderParts) + " parts");
  if (robot.max_manipulations < 0 || robot.max_manipulations > 8)
    throw InputError("bad_robot", "robot.max_manipulations",
                     "max_manipulations must be between 0 and 8, got " +
                         std::to_string(robot.max_manipulations));
  PoseTables t;
  t.parts = parts;
  t.robot = robot;
  t.defaults = default_layout(parts);
  auto reach = std::make_shared<PoseReach>();
  for (const Part& part : parts) {
    const Presentation& def =
        *std::find_if(t.defaults.begin(), t.defaults.end(),
                      [&](const Presentation& p) { return p.part == part.name; });
    PartPoses pp;
    pp.part = part.name;
    pp.location = def.location;
    PartReach pr;
    // The default first, exactly as default_layout gives it (advice returns it unchanged);
    // build_regrasp throws for a default with no grasp, as plan_assembly would.
    pp.poses.push_back(def.cells);
    pr.by_pose.push_back(build_regrasp(part, def, robot));
    pp.acquisitions.push_back(pr.by_pose.back().acquisition);
    const Cells def_canonical = vertical_canonical(def.cells);
    for (const Cells& pose : stable_poses(part)) {
      if (vertical_canonical(pose) == def_canonical) continue;
      try {
        pr.by_pose.push_back(
            build_regrasp(part, Presentation{part.name, def.location, pose}, robot));
      } catch (const InputError&) {
        continue;  // RULES.md 3: no valid downward grasp, so not a legal presentation
      }
      pp.poses.push_back(pose);
      pp.acquisitions.push_back(pr.by_pose.back().acquisition);
    }
    merge(pr, robot.max_manipulations);
    t.poses.push_back(std::move(pp));
    reach->parts.push_back(std::move(pr));
  }
  t.reach = std::move(reach);
  t.seconds = (now_ns() - start) * 1e-9;
  return t;
}

}  // namespace somaplan
