// The stable order with put grasps (RULES.md 4), for one fixed-position solution.
//
// Every target cell belongs to exactly one part of the solution, so every rule of section 4
// becomes a relation between parts, computed once per solution (build_model) as bit masks over
// part indices: a part may enter the assemblage S (the set of parts already in) when
//   4.1 path:    no part of S has a cell above one of its cubies      (above & S == 0)
//   4.2 support: every part under an unsupported cubie is in S        (support & ~S == 0)
//   4.3 fingers: some put grasp has no part of S in its finger cells  (fingers & S == 0)
//   4.4 gripper: ... and no part of S standing higher than its cubie  (gripper & S == 0)
//   5   regrasp: ... and the grasp is reachable within the per-part manipulation limit.
// 4.1-4.4 only ever get worse as S grows (monotone); 4.2 only gets better. The last part may
// instead be pushed (RULES.md 4): its push options are evaluated once at S = all but it.
//
// Two searches over assemblage states S (bit masks; each state examined at most once, which is
// what makes the source's "threesome cycling" impossible):
// - best_order: a dynamic program over S, layer by layer (|S| = 0, 1, ...), keeping for each S
//   the cheapest (manipulations, pushes) way to reach it: the best order exactly.
// - first_order: depth-first, cheapest grasp first, with refuted states memoized and
//   failure-directed backjumping to the culprit in the way of the fingers.
// - verdict: a max-min dynamic program giving, for the census, how far along the rules the best
//   order gets and the fewest manipulations per part any order needs.
#pragma once

#include <cstdint>
#include <vector>

#include "regrasp.h"
#include "somaplan/assemble/assembly.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/solve/solver.h"

namespace somaplan::detail {

using PartMask = uint64_t;
inline constexpr int kMaxOrderParts = 64;

// One way to put a part in: a downward grasp at its final pose, possibly the last-part push.
struct PutOption {
  Grasp grasp;           // at the final pose, target frame
  int push = 0;          // 0: straight down; +1/-1: put down displaced along the axis, pushed
  int cost = -1;         // manipulations (regrasp level); -1: unreachable
  int node = -1;         // regrasp node
  PartMask fingers = 0;  // 4.3: parts in the finger cells (push: also in or above the
                         // displaced cells, and in the far finger cell)
  PartMask gripper = 0;  // 4.4: parts with a cubie higher than the gripped cubie
};

struct PartEntry {
  PartMask above = 0;          // 4.1
  PartMask support = 0;        // 4.2
  bool unsupportable = false;  // a cubie hangs over a cell outside the target, above the table
  std::vector<PutOption> straight;
  std::vector<PutOption> push;  // only for the last part
};

struct SolutionModel {
  int n = 0;
  PartMask all = 0;
  std::vector<PartEntry> parts;
  // RULES.md 7's touching relation: touch_x[p] holds the parts touching p's -x faces.
  std::vector<PartMask> touch_x, touch_y;
  // Scratch space reused by build_model when a model is rebuilt in place.
  std::vector<int> grid_scratch;
  std::vector<PartMask> above_scratch;
  std::vector<PartMask> higher_scratch;
};

// Rule levels, in pipeline order: an entry that passes all of 4.1-4.4 and regrasp within m
// manipulations scores kGraspable + 1 + (max_manipulations - cost).
enum Level : int {
  kFailsPath = 0,
  kFailsSupport = 1,
  kFailsFingers = 2,
  kFailsGripper = 3,
  kGraspable = 4,  // 4.1-4.4 hold; no reachable grasp within the limit
};

// Builds the per-solution relations. regrasp is indexed by part. Throws InputError for more
// than kMaxOrderParts parts.
SolutionModel build_model(const Shape& target, const PartSet& parts, const Solution& solution,
                          const std::vector<PartRegrasp>& regrasp);
// The same, rebuilding *out in place (no allocation once its vectors have grown).
void build_model(const Shape& target, const PartSet& parts, const Solution& solution,
                 const std::vector<PartRegrasp>& regrasp, SolutionModel* out);

using somaplan::OrderStats;

// One part's entry in an order.
struct OrderEntry {
  int part = 0;
  int option = 0;  // index into straight (push == false) or push
  bool pushed = false;
};

struct Order {
  std::vector<OrderEntry> entries;
  int manipulations = 0;
  int pushes = 0;
};

// The census verdict for one solution (max-min dynamic program).
struct Verdict {
  int with_push = kFailsPath;  // best level over orders allowing the last-part push
  int no_push = kFailsPath;    // ... without it
};

// max_manipulations is the per-part limit; allow_push whether the last part may be pushed
// (false: with_push == no_push).
Verdict verdict(const SolutionModel& m, int max_manipulations, bool allow_push, OrderStats* stats);

// verdict(...).with_push alone, the planner's classification, cheaper below kGraspable: there
// the level is the highest some order keeps at every entry, and a depth-first search stops at
// the first such order where the dynamic program goes through every state.
int verdict_with_push(const SolutionModel& m, int max_manipulations, bool allow_push,
                      OrderStats* stats);

// The best order (fewest manipulations, then pushes), or false. deadline_ns: steady clock time
// in ns after which the search gives up (0: none), setting stats->bored.
bool best_order(const SolutionModel& m, int max_manipulations, bool allow_push, int64_t deadline_ns,
                Order* out, OrderStats* stats);

// Switches for measuring what each pruning of first_order saves (bench, tests).
enum class DeadParts {
  off,          // no dead-part rule: the plain search over orders
  at_dead_end,  // only where no part can enter; then backjump to the youngest culprit
  eager,        // at every state: refute it as soon as a missing part is dead
};
struct SearchOptions {
  DeadParts dead_parts = DeadParts::eager;
  bool memo = true;  // never examine a refuted assemblage state twice
};

// Some order, found depth-first, or false.
bool first_order(const SolutionModel& m, int max_manipulations, bool allow_push,
                 int64_t deadline_ns, Order* out, OrderStats* stats,
                 const SearchOptions& options = {});

int64_t now_ns();

}  // namespace somaplan::detail
