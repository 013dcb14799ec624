// The general solution finder: every way the parts fill the target exactly.
//
// The search is exact cover on bitboards. Each node keeps the list of placements still live
// (inside the empty cubicles, of a part not yet used), narrowed from its parent's; a placement
// whose child would leave an empty cubicle or an unused part with no live placement is cut
// before the child exists. A node branches on the item with the fewest live options: an empty
// cubicle, or a part (live placements times copies left). The source's search (fill the first
// empty cubicle of a static order, cut after the node by the walled-off region check) stays
// selectable (source_search_options()), and every technique is an option, named where it acts
// in solver.cc and counted in SolveStats, so bench/solver_bench.cc can switch each off.
//
// Threading: Mode::all and Mode::count and Mode::distinct split the tree a few levels down into
// a few hundred tasks taken from a shared counter by options.threads threads (each task starts
// from the live list the split left it; the calling thread searches alone for the first half
// millisecond, so a small tree pays for no threads; with no sink, a tree of at most 16k nodes
// is searched unsplit on the calling thread before any split). The sink is then
// called from those threads, one call at a time (or concurrently with concurrent_sink); with
// threads == 1 solutions arrive in a deterministic order.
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
  // The live search's dead-cubicle cut subsumes most of it (the cube: 42 cuts in 140,077
  // checks), so it is off by default; source_search_options() turns it on.
  bool check_walled_off_regions = false;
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

  // The search core (issue 13). Off: the source's search as it was.
  // Per-node live placement lists, narrowed from the parent's; dead cubicles and dead parts
  // (no live placement left) cut a child before it exists.
  bool live_placements = true;
  // With live_placements: branch on the empty cubicle with the fewest live placements (counted
  // exactly up to 7) rather than the first empty one in the static order of optimisation 4.
  // Off, solutions arrive in the source's order (the assembly planner's plan ranking relies on
  // it for its tie-break).
  bool fewest_live_options = true;
  // With fewest_live_options: cover counts are compared exactly up to 15 (off: up to 7, as
  // before issue 13; above the cap the static order breaks ties).
  bool exact_counts_to_16 = true;
  // With fewest_live_options: parts are items too; a part's options are its live placements
  // times its copies left, and it is chosen when that is fewer than the best cubicle's.
  bool branch_on_parts = true;
  // With live_placements: before narrowing a child's list, cut it when the placement just made
  // seals in an empty cubicle, or two, next to it, and every part is larger.
  bool sealed_pocket_cut = true;
  // Symmetry breaking (distinct mode, orbit expansion) restricts the symmetric part with the
  // fewest placements per orbit (the fewest root subtrees); off, the rule before issue 13
  // (least stabilizer work per placement, which ties for most parts).
  bool fewest_orbit_representatives = true;
  // Targets of at most 64 cubicles use one 64-bit word per board (off: two words).
  bool one_word_fast_path = true;
  // The live-list narrowing with AVX2 where the CPU has it (checked at run time); the scalar
  // path gives the same lists, so every count is the same.
  bool simd = true;
  // With simd, on one-word boards (x86-64 with AVX2, POPCNT and BMI1): a node whose live list
  // has at most 768 placements searches its subtree on the list's bit columns (per cubicle, the
  // set of entries covering it, transposed once): each descendant's list is a 768-bit subset,
  // narrowed by AND-NOT of the columns of the placement's cubicles, and cover counts are
  // popcounts. The same tree, node
  // for node, with the same counts (mems included) as the lists it replaces.
  bool bit_columns = true;

  int threads = 2;
  // Tasks the tree is split into for threads > 1 (at least; a level is split whole).
  int split_tasks = 256;
  // The sink may be called concurrently from the search threads (it must be thread-safe);
  // off, calls are serialised by the solver. Lets a sink's own work use every thread.
  bool concurrent_sink = false;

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
  uint64_t nodes = 0;              // search nodes entered (one per placement made and not cut,
                                   // plus the root)
  uint64_t placements_tried = 0;   // placement-fit tests ("mems" of this search)
  uint64_t region_checks = 0;      // walled-off region checks run
  uint64_t region_prunes = 0;      // nodes cut by the walled-off region check
  uint64_t dead_cells = 0;         // children cut before they exist: an empty cubicle unreachable
  uint64_t dead_parts = 0;         // ... an unused part with fewer live placements than copies
  uint64_t sealed_pockets = 0;     // ... a pocket of 1 or 2 empty cubicles sealed in (cheap test)
  uint64_t part_branches = 0;      // nodes that branched on a part rather than a cubicle
  uint64_t tasks = 0;              // units of parallel work the tree was split into
  uint64_t column_subtrees = 0;    // subtrees searched on bit columns (options.bit_columns)
  bool simd_used = false;          // the AVX2 narrowing ran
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
  // The split of the tree: tasks_done / tasks_total estimates the fraction searched (tasks are
  // unequal; it is a progress bar, not a forecast). tasks_total is set once the split is made.
  std::atomic<uint64_t> tasks_total{0};
  std::atomic<uint64_t> tasks_done{0};
};

// The source's search, as the solver was before issue 13: no live lists, the static order,
// the walled-off region check. For comparison (bench/solver_bench.cc reports ratios to it).
SolverOptions source_search_options();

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
