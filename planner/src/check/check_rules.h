// Private to the plan checker (check.h): its own small geometry and one function per rule of
// RULES.md, each named after its section. check.cc replays a plan through them in order; the
// checker's tests call them directly where a rule cannot be reached through a whole plan (4.1
// path is implied by 4.2 support at the earlier steps, see check.cc).
//
// The referee shares no code with the planner beyond the plain data types of geometry.h and
// plan.h: the rotations, congruence and stability tests below are its own.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "somaplan/check/check.h"
#include "somaplan/geometry/geometry.h"
#include "somaplan/plan/plan.h"

namespace somaplan::check {

// ---- The referee's geometry (check_geometry.cc) ----

// q quarter turns about the positive axis (0 x, 1 y, 2 z), right-hand rule.
Rotation quarter_turn(int axis, int q);
Rotation product(const Rotation& outer, const Rotation& inner);  // outer after inner
// The 24 proper rotations (det +1), identity first.
const std::array<Rotation, 24>& proper_rotations();

Cell unit(FingerAxis a);  // (1,0,0) or (0,1,0)
int min_z(const Cells& cells);
int max_z(const Cells& cells);
bool contains(const Cells& cells, Cell c);
bool has_duplicates(const Cells& cells);  // cells need not be sorted
// Sorted copy translated so that its bounding box's minimum corner is the origin.
void normalized(const Cells& cells, Cells& out);
// Whether pose is the part under some proper rotation and a translation (as cell sets; a pose
// with a duplicate cell is never congruent). scratch buffers are reused.
bool congruent_to_part(const Cells& part, const Cells& pose, Cells& scratch_a, Cells& scratch_b);
// RULES.md 6, for cells whose lowest layer is z = min_z(cells): the centre of the cubie centres,
// seen from above, lies strictly inside the convex hull of the lowest layer's squares.
bool stable_resting(const Cells& cells);

// ---- The assemblage: which part fills each cubicle of the target ----

class Assemblage {
 public:
  static constexpr int kOutside = -2;  // not a cubicle of the target
  static constexpr int kEmpty = -1;

  Assemblage(const Cells& target, const PartSet& parts);

  // Part index at c, kEmpty, or kOutside.
  int owner(Cell c) const;
  bool occupied(Cell c) const { return owner(c) >= 0; }
  void add(const Cells& cells, int part);  // cells outside the target are ignored
  bool empty() const { return count_ == 0; }
  int max_z() const { return max_z_; }  // of the cubies in; meaningless when empty()
  int top_z() const { return top_z_; }  // of the target
  const std::string& name(int part) const { return (*parts_)[part].name; }

 private:
  const PartSet* parts_;
  std::vector<std::pair<Cell, int>> cells_;  // sorted by cell
  int count_ = 0;
  int max_z_ = 0;
  int top_z_ = 0;
};

// A rule's verdict before the driver adds the step and the part.
std::optional<Violation> broken(std::string rule, std::string message, Cells cells = {});

// ---- Rules (check_rules.cc). Each returns the violation it finds, or nullopt. ----

// 1: the target's lowest layer stands on the table (z = 0) and has no duplicate cell.
std::optional<Violation> rule1_target(const Shape& target);
// 1: the part set: non-empty, names unique and non-empty, parts non-empty, volume = target's.
std::optional<Violation> rule1_part_set(const PartSet& parts, const Shape& target);
// 2: centre is the centre cell of the target's bounding box.
std::optional<Violation> rule2_centre(const Shape& target, Cell centre);
// 2: the presented cells are the part's, resting on z = 0 (stability is rule6_stable).
std::optional<Violation> rule2_presented(const Part& part, const Cells& presented, Cells& sa,
                                         Cells& sb);
// 6: stable resting on the table; what names the pose in the message.
std::optional<Violation> rule6_stable(const Cells& cells, const char* what);
// 3: the acquisition grasp on the presented pose (downward; get needs both axes free).
std::optional<Violation> rule3_acquisition(const Cells& presented, Acquisition acquisition,
                                           const Grasp& grasp);

// The part as the gripper holds it: cells relative to the gripped cubie (which is the origin),
// and the finger axis, both up to a turn about the vertical.
struct Held {
  Cells cells;
  FingerAxis axis = FingerAxis::x;
};
void hold(const Cells& cells, const Grasp& grasp, Held& held);  // held = cells - grasp.cubie

// Whether some k in 0..3 with Rz^k mapping held.axis onto +-to.axis gives
// after * Rz^k * held + to.cubie == pose (as cell sets). pose_sorted must be sorted.
bool reaches(const Held& held, const Rotation& after, const Grasp& to, const Cells& pose_sorted,
             Cells& scratch);

// 5: at most robot.max_manipulations manipulations.
std::optional<Violation> rule5_count(const Step& step, const RobotSettings& robot);
// 5: one manipulation from held; on success held becomes the pose after the get (and untilt).
// The stability of the table pose is rule 6 and reported as "6 stable".
std::optional<Violation> rule5_manipulation(const Manipulation& m, int index,
                                            const RobotSettings& robot, Held& held,
                                            Cells& scratch_a, Cells& scratch_b);
// 5: the put grasp and final cells are the held pose turned about the vertical.
std::optional<Violation> rule5_put_reachable(const Held& held, const Cells& final_cells,
                                             const Grasp& put_grasp, Cells& scratch_a,
                                             Cells& scratch_b);
// 1: final cells congruent to the part.
std::optional<Violation> rule1_final_congruent(const Part& part, const Cells& final_cells,
                                               Cells& sa, Cells& sb);
// 1: final cells are cubicles of the target not yet filled.
std::optional<Violation> rule1_cover(const Cells& final_cells, const Assemblage& a);
// 4.1: no cubicle of the assemblage lies above a cubie of cells.
std::optional<Violation> rule4_1_path(const Cells& cells, const Assemblage& a);
// 4.2: every cubie without one of its own part below stands on the table or the assemblage.
std::optional<Violation> rule4_2_support(const Cells& cells, const Assemblage& a);
// 4.3: the downward grasp is valid with the assemblage present: cubie in the top layer, finger
// cells free of the part and the assemblage.
std::optional<Violation> rule4_3_fingers(const Cells& cells, const Grasp& grasp,
                                         const Assemblage& a);
// 4.4: gripper clearance: grasp.cubie.z >= max z of the assemblage.
std::optional<Violation> rule4_4_clearance(const Grasp& grasp, const Assemblage& a);
// 4: the last-part push, with the final pose's own rules 4.1/4.2 checked by the caller.
std::optional<Violation> rule4_push(const Step& step, bool last, const RobotSettings& robot,
                                    const Assemblage& a);

// 7: pad offsets from the final cells. offsets[i] = {x, y} for finals[i]; a cycle is a
// violation naming the parts on it.
std::optional<Violation> rule7_pad_offsets(const std::vector<const Cells*>& finals,
                                           const std::vector<std::string>& names,
                                           std::vector<std::pair<int, int>>& offsets);

// 9: a plan claiming the default robot has the robot defaults RULES.md states (check_defaults.cc).
std::optional<Violation> rule9_default_robot(const RobotSettings& robot);
// 9: a plan claiming the default presentations presents the part as RULES.md 2 says: the
// table for the Soma set (location and pose, up to a turn about the vertical), the rule for
// other part sets (isolated cubie up where a stable pose has one, else more than one layer with
// the fewest top cubies).
std::optional<Violation> rule9_default_presentation(const PartSet& parts, const Part& part,
                                                    const std::string& location,
                                                    const Cells& presented);

}  // namespace somaplan::check
