// The general solution finder: every way the parts fill the target exactly.
//
// The search is exact cover on bitboards: fill the first empty cubicle (in a precomputed cell
// order) with every placement of an unused part that covers it and fits. The source's
// optimisations are options here so their effect can be measured (bench/solver_bench.cc); each is
// named where it acts in solver.cc and counted in SolveStats.
//
// Threading: Mode::all and Mode::count and Mode::distinct split the root of the tree over
// options.threads threads. The sink is then called concurrently and must be thread-safe;
// with threads == 1 solutions arrive in a deterministic order.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "somaplan/geometry/geometry.h"
#include "somaplan/geometry/parts.h"

namespace somaplan {

enum class SolveMode {
  first,     // stop after the first solution
  all,       // every fixed-position solution
  count,     // as all, but the sink is not called
  distinct,  // one solution per class under the target's symmetries (symmetry breaking)
};

struct SolverOptions {
  // Optimisation 1 (precomputed placements) is the search's representation and always on.
  // Optimisation 2: keep one of each set of equivalent rotations of a part.
  bool remove_symmetric_rotations = true;
  // Optimisation 3: after every placement, every walled-off region of empty cubicles must be
  // fillable by some sub-multiset of the parts left (generalises the source's divisible-by-4).
  bool check_walled_off_regions = true;
  // Optimisation 4: fill the cubicle with the fewest alternatives first (static cell order by
  // the number of placements covering each cell).
  bool fewest_alternatives_first = true;
  // Optimisation 5: try orientations with a single cubie sticking up first (finds assemblable
  // solutions sooner; changes order, not counts).
  bool sticking_up_first = true;

  // Mode::all and Mode::count: search one solution per symmetry class and report each class's
  // images (exact: images that coincide are reported once). Off, or with allow_orientation set,
  // every fixed-position solution is searched for directly.
  bool expand_orbits = true;

  int threads = 2;

  // A placement is only generated for (part, orientation) pairs this accepts; empty = all.
  // The assembly planner uses it to drop orientations a part can never be brought into
  // (failure-directed backtracking into the solution finder, decided before the search).
  // orientation indexes orientations(part.cells).
  std::function<bool(int part, int orientation)> allow_orientation;
};

// One part of a solution. cells are in the target's coordinates.
struct PlacedPart {
  int part = 0;         // index into the part set
  int orientation = 0;  // index into orientations(parts[part].cells)
  int rotation = 0;     // a proper rotation index: cells = rotate(part.cells, rotation) + offset
  Cells cells;
};

// A solution: one PlacedPart per part, in part-set order.
struct Solution {
  std::vector<PlacedPart> parts;
};

// The finder counts its own work. All counters are totals over all threads.
struct SolveStats {
  uint64_t nodes = 0;              // search nodes entered (one per placement made, plus root)
  uint64_t placements_tried = 0;   // placement-fit tests ("mems" of this search)
  uint64_t region_checks = 0;      // walled-off region checks run
  uint64_t region_prunes = 0;      // nodes cut by the walled-off region check
  uint64_t solutions = 0;          // solutions found (in distinct mode: classes)
  uint64_t placements = 0;         // placements precomputed inside the target
  uint64_t rotations_removed = 0;  // part rotations dropped as equivalent to a kept one
  uint64_t sticking_up_orientations = 0;     // orientations moved to the front by optimisation 5
  uint64_t symmetry_placements_removed = 0;  // first-part placements cut by symmetry breaking
  int symmetries = 0;  // order of the target's symmetry group used (distinct mode)
  bool cancelled = false;
  double seconds = 0;
};

// Shared with a running solve from another thread: request a stop, watch progress.
struct SolveControl {
  std::atomic<bool> cancel{false};
  // Asked every few thousand nodes, on the searching threads (so it must be thread-safe and
  // cheap): return true to stop as if cancelled. Lets a caller stop the search between
  // solutions, e.g. for a job's own cancel flag or deadline.
  std::function<bool()> should_stop;
  std::atomic<uint64_t> nodes{0};      // updated every few thousand nodes
  std::atomic<uint64_t> solutions{0};  // updated at every solution
};

// Return false to stop the search.
using SolutionSink = std::function<bool(const Solution&)>;

// Solves. target and parts must have passed validate(); throws InputError otherwise.
// control may be null. sink may be empty.
SolveStats solve(const Shape& target, const PartSet& parts, SolveMode mode,
                 const SolverOptions& options, SolveControl* control, const SolutionSink& sink);

// A symmetry of the target: a rotation (proper or improper) followed by the translation that
// maps the target's cells onto themselves. For an improper one, parts map to their mirrors.
struct Symmetry {
  int rotation = 0;
  Cell offset;
};

// The symmetries of the problem: the target's self-maps; improper ones only when every part has
// a mirror partner in the set (mirror_partners). Includes the identity.
std::vector<Symmetry> problem_symmetries(const Shape& target, const PartSet& parts);

// Only the turns about the vertical axis that map the target onto itself (assembly symmetry).
std::vector<Symmetry> vertical_symmetries(const Shape& target);

// The image of a solution under a symmetry (part indices mapped to mirror partners for an
// improper one, so that the result is again a solution of the same part set).
Solution apply_symmetry(const Solution& s, const Symmetry& sym, const PartSet& parts);

// A canonical key for a solution: for each target cell in sorted order, the index of the part
// covering it (parts of identical shape share the lowest index among them). Two solutions are
// the same fixed-position solution iff their keys are equal.
std::vector<int> solution_key(const Solution& s, const Shape& target, const PartSet& parts);

}  // namespace somaplan
