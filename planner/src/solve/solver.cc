// The general solution finder (solver.h).
//
// Search state, explicit and small (one per thread): the board `occupied` (a bitmask of filled
// cubicles), `remaining[k]` parts of each kind still to place, `floor[k]` (placements of kind k
// below it are excluded: see branching on a part), the stack of placements made, and per depth
// the live list (Level). Two cores share everything else (tasks, leaves, orbits):
//  - the live search (dfs_live): a node's live list is its parent's narrowed by the placement
//    just made (narrow); a child with a dead cubicle or a dead part is cut before it exists;
//    the node branches on the item with the fewest live options (choose); once a list is
//    short (bit columns, columns_subtree), its subtree runs the same search on the list's
//    transpose, each descendant's list a bit set;
//  - the source's search (dfs): fill the lowest-numbered empty cubicle with each placement
//    anchored there whose kind is still available and whose cubicles are empty, then cut by the
//    walled-off region check.
// Work is counted in nodes (states entered) and mems (placement-fit tests).
#include <algorithm>
#include <bit>
#include <bitset>
#include <cassert>
#include <chrono>
#include <mutex>
#include <numeric>
#include <thread>

#include "bitmask.h"
#include "narrow.h"
#include "placements.h"
#include "somaplan/core/errors.h"
#include "somaplan/solve/solver.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SOMAPLAN_BIT_COLUMNS 1
#include <immintrin.h>
#endif

namespace somaplan {

namespace {

using detail::Bitmask;
using detail::Expansion;

constexpr int kPollInterval = 4096;  // nodes between looks at the cancel flag
// Nodes within which a tree counts as small: searched unsplit on one thread (see
// Search::small_tree_searched).
constexpr uint64_t kSmallTree = uint64_t{1} << 14;
// Search time on one thread before the others are started (see Search::run).
constexpr std::chrono::microseconds kHelperDelay{500};

// Subset sums of the parts left: bit s is set when some sub-multiset has s cubies in all.
using Sums = std::bitset<kDefaultMaxCells + 1>;

// A unit of parallel work: a prefix of placements from the root, and for symmetry breaking the
// symmetries that fix that prefix's first placement (the residual group left to check at leaves).
struct Task {
  std::vector<int> prefix;
  std::vector<int> stabilizer;   // indices into Expansion::symmetries; empty = no leaf check
  bool regions_checked = false;  // its last placement passed the walled-off region check
  std::vector<uint32_t> floor;   // live search: per kind, see Worker::floor; empty = all zero
};

template <int W>
class Search {
 public:
  using Mask = Bitmask<W>;

  Search(const Expansion& ex, const Shape& target, const PartSet& parts, SolveMode mode,
         const SolverOptions& options, SolveControl* control, const SolutionSink& sink)
      : ex_(ex),
        target_(target),
        parts_(parts),
        mode_(mode),
        options_(options),
        control_(control),
        sink_(sink) {
    // Orbit expansion: all fixed-position solutions are the images of the distinct ones under
    // the problem's symmetries, so search for one per class and map each to its whole class.
    // Only valid when the placements themselves are symmetric (no orientation filter).
    all_kinds_single_ = std::all_of(ex.kinds.begin(), ex.kinds.end(),
                                    [](const detail::Kind& k) { return k.members.size() == 1; });
    expand_orbits_ = (mode == SolveMode::all || mode == SolveMode::count) &&
                     options.expand_orbits && !options.allow_orientation &&
                     ex.symmetries.size() > 1;
    const int kinds = static_cast<int>(ex.kinds.size());
    for (int b = 0; b < ex.n; ++b) full_.set(b);
    masks_.reserve(ex.placements.size());
    for (const auto& p : ex.placements) kind_of_.push_back(p.kind);
    for (const auto& p : ex.placements) {
      Mask m;
      for (int b : p.bits) m.set(b);
      masks_.push_back(m);
    }
    // anchor_[bit * kinds + kind] = first placement of that kind anchored at bit; +1 = end.
    anchor_.assign(static_cast<size_t>(ex.n) * kinds + 1, 0);
    for (size_t i = 0, slot = 0; slot < anchor_.size(); ++slot) {
      while (i < ex.placements.size() &&
             ex.placements[i].anchor * kinds + ex.placements[i].kind < static_cast<int>(slot)) {
        ++i;
      }
      anchor_[slot] = static_cast<uint32_t>(i);
    }
    anchor_.back() = static_cast<uint32_t>(ex.placements.size());
    neighbours_.resize(ex.n);
    for (int b = 0; b < ex.n; ++b) {
      for (int c : ex.neighbours[b]) neighbours_[b].set(c);
    }
    // The cubicles around each placement, and the smallest part: a sealed-in pocket next to a
    // placement that is smaller than every part can never be filled.
    halo_.resize(masks_.size());
    for (size_t id = 0; id < masks_.size(); ++id) {
      for (int b : ex.placements[id].bits) halo_[id] |= neighbours_[b];
      halo_[id] = halo_[id].and_not(masks_[id]);
    }
    smallest_part_ = ex.n;
    for (const detail::Kind& k : ex.kinds) smallest_part_ = std::min(smallest_part_, k.size);
    live_ = options.live_placements;
    fewest_ = live_ && options.fewest_live_options;
    simd_ = live_ && W == 1 && options.simd && detail::avx2_available();
#ifdef SOMAPLAN_BIT_COLUMNS
    columns_ = simd_ && options.bit_columns && detail::columns_available();
#endif
    if (live_) {
      // The root's live list: every placement, grouped by kind, ascending ids within a kind (so
      // the placements anchored at one cubicle keep the source's kind-then-orientation order).
      std::vector<uint32_t> ids(ex.placements.size());
      std::iota(ids.begin(), ids.end(), 0u);
      std::stable_sort(ids.begin(), ids.end(), [&](uint32_t a, uint32_t b) {
        return ex.placements[a].kind < ex.placements[b].kind;
      });
      root_.ids = ids;
      for (uint32_t id : ids) root_.masks.push_back(masks_[id]);
      root_.begin.assign(kinds + 1, 0);
      for (uint32_t id : ids) ++root_.begin[ex.placements[id].kind + 1];
      for (int k = 0; k < kinds; ++k) root_.begin[k + 1] += root_.begin[k];
      pad(root_);
    }
  }

  SolveStats run() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<Task> base = base_tasks();
    if (small_tree_searched(base)) return finish(start);
    std::vector<Task> tasks = root_tasks(std::move(base));
    int threads = std::max(1, options_.threads);
    if (mode_ == SolveMode::first) threads = 1;
    threads = std::min<int>(threads, static_cast<int>(tasks.size()));
    std::atomic<size_t> next{0};
    std::vector<Worker> workers(std::max(threads, 1), Worker(ex_, parts_.size()));
    stats_.tasks = tasks.size();
    if (control_) control_->tasks_total.store(tasks.size());
    // The calling thread searches at once; the other threads start only once it has been at it
    // for kHelperDelay with tasks left, so that a small tree (a Soma figure: a millisecond or
    // less) does not pay for starting and joining threads.
    std::vector<std::thread> pool;
    pool.reserve(threads);
    auto work = [&](Worker& w, auto&& between_tasks) {
      for (size_t t; (t = next.fetch_add(1)) < tasks.size() && !stop_.load();) {
        poll(w);  // a look at the cancel flag per task, too: a small tree has few polls
        if (stop_.load()) break;
        if (live_) {
          run_live_task(w, tasks[t], t < snapshots_.size() ? &snapshots_[t] : nullptr);
        } else {
          run_task(w, tasks[t]);
        }
        if (control_) control_->tasks_done.fetch_add(1, std::memory_order_relaxed);
        between_tasks();
      }
      poll(w);  // the last nodes' count, and the final look at the cancel flag
    };
    auto start_helpers = [&] {
      if (threads <= 1 || !pool.empty() || next.load() >= tasks.size()) return;
      if (std::chrono::steady_clock::now() - start < kHelperDelay) return;
      for (int i = 1; i < threads; ++i) {
        pool.emplace_back([&, i] { work(workers[i], [] {}); });
      }
    };
    work(workers[0], start_helpers);
    for (auto& t : pool) t.join();
    for (const Worker& w : workers) add_counts(w);
    return finish(start);
  }

  SolveStats finish(std::chrono::steady_clock::time_point start) {
    stats_.placements = ex_.placements.size();
    stats_.rotations_removed = ex_.rotations_removed;
    stats_.sticking_up_orientations = ex_.sticking_up_orientations;
    stats_.cancelled = cancelled_.load();
    stats_.simd_used = simd_;
    stats_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats_;
  }

 private:
  // A live list: placements grouped by kind (kind k is [begin[k], begin[k+1])), each with its
  // mask beside its id so that narrowing reads one array in order. slice[] and sat are, once
  // counted (count_cover), the number of live placements covering each cubicle in bit slices:
  // the sum of 2^s slice[s], or kCountCap and more where sat is set.
  struct Level {
    std::vector<Mask> masks;
    std::vector<uint32_t> ids;
    std::vector<uint32_t> begin;
    std::vector<uint32_t> children;  // for_each_child's scratch: indices of one kind's children
    Mask slice[detail::kCountSlices], sat;
    uint32_t size() const { return begin.back(); }
  };

  // The vector loops work in groups of four and may read or write up to three entries past a
  // list's end: every list's arrays have kSlack entries of room beyond its live ones.
  static constexpr uint32_t kSlack = 4;
  static void pad(Level& l) {
    l.masks.resize(l.size() + kSlack);
    l.ids.resize(l.size() + kSlack);
    l.children.resize(l.size() + kSlack);
  }

  // Bit columns (see columns_subtree): a list of at most kColumnEntries entries, transposed.
  struct Columns {
    alignas(32) uint64_t col[64][detail::kColumnWords];  // entries covering each cubicle
    // Entries of each kind (<= 64 kinds), and a zero word past the last (see kind_words).
    alignas(32) uint64_t kind[64][detail::kColumnWords + 1];
    uint8_t kind_words[64][2];        // per kind, the words [first, end) its entries occupy
    const uint64_t* masks = nullptr;  // the list's (the subtree root's level, left unchanged)
    const uint32_t* ids = nullptr;
  };

  // One per thread, each on its own cache lines: the counters change at every node, and two
  // workers sharing a line made two threads slower than one.
  struct alignas(64) Worker {
    Worker(const Expansion& ex, size_t parts)
        : remaining(ex.kinds.size()),
          floor(ex.kinds.size(), 0),
          stack(static_cast<size_t>(ex.n) + 1, -1),
          levels(parts + 1) {
      for (size_t k = 0; k < ex.kinds.size(); ++k) {
        remaining[k] = static_cast<int>(ex.kinds[k].members.size());
      }
      for (Level& l : levels) l.begin.assign(ex.kinds.size() + 1, 0);
    }
    std::vector<int> remaining;  // parts left per kind
    // Live search, after branching on a kind with copies: placements of kind k with ids below
    // floor[k] are excluded, so the copies are placed in increasing id order (each set of
    // placements of the kind is then found once, by its least id).
    std::vector<uint32_t> floor;
    std::vector<int> stack;            // placement index per depth
    std::vector<Level> levels;         // live search: the live list per depth
    std::vector<Columns> columns;      // bit columns: the subtree's (one, made on first use)
    std::vector<uint32_t> kind_count;  // bit columns: per depth and kind, live entries
    const std::vector<int>* stabilizer = nullptr;
    uint64_t nodes = 0, tried = 0, region_checks = 0, region_prunes = 0, solutions = 0;
    uint64_t dead_cells = 0, dead_parts = 0, part_branches = 0, sealed_pockets = 0;
    uint64_t column_subtrees = 0;
    uint64_t unflushed_nodes = 0;
  };

  void add_counts(const Worker& w) {
    stats_.nodes += w.nodes;
    stats_.placements_tried += w.tried;
    stats_.region_checks += w.region_checks;
    stats_.region_prunes += w.region_prunes;
    stats_.solutions += w.solutions;
    stats_.dead_cells += w.dead_cells;
    stats_.dead_parts += w.dead_parts;
    stats_.part_branches += w.part_branches;
    stats_.sealed_pockets += w.sealed_pockets;
    stats_.column_subtrees += w.column_subtrees;
  }

  // ---- Root tasks -------------------------------------------------------------------------

  // The tasks before any split: the symmetry representatives, or the root alone.
  std::vector<Task> base_tasks() {
    std::vector<Task> tasks;
    if ((mode_ == SolveMode::distinct || expand_orbits_) && ex_.symmetries.size() > 1) {
      tasks = symmetry_breaking_tasks();
    } else {
      tasks.push_back({});
    }
    return tasks;
  }

  // A small tree is not split (split_tasks would cut a Soma figure's ~1k-node tree into
  // hundreds of tasks, costing more than the second core gives): with no sink to call (so an
  // abandoned trial leaves no trace), the base tasks are first searched on this thread alone
  // within kSmallTree nodes. True when that finished the search; its counts are then the
  // result. Otherwise everything it did is dropped and the search runs split as usual (the
  // counts and the tree are the same either way; at most kSmallTree nodes are wasted).
  bool small_tree_searched(const std::vector<Task>& base) {
    if (!live_ || options_.threads <= 1 || sink_ || mode_ == SolveMode::first) return false;
    if (control_ && (control_->cancel.load() || (control_->should_stop && control_->should_stop())))
      return false;  // stopped already: the usual path says so
    Worker w(ex_, parts_.size());
    SolveControl* const control = control_;
    control_ = nullptr;  // the trial's progress is not reported (it may be dropped)
    budget_ = kSmallTree;
    for (const Task& t : base) {
      run_live_task(w, t, nullptr);
      if (stop_.load()) break;
    }
    budget_ = 0;
    control_ = control;
    if (stop_.load()) {  // over budget (cancellation is not looked at during the trial)
      stop_.store(false);
      return false;
    }
    add_counts(w);
    stats_.tasks = base.size();
    if (control_) {
      control_->nodes.fetch_add(w.nodes);
      control_->solutions.fetch_add(w.solutions);
      control_->tasks_total.store(base.size());
      control_->tasks_done.store(base.size());
    }
    return true;
  }

  std::vector<Task> root_tasks(std::vector<Task> tasks) {
    // Split further until both cores have enough pieces to balance (one level at a time).
    const size_t wanted = options_.threads > 1 && mode_ != SolveMode::first
                              ? static_cast<size_t>(std::max(1, options_.split_tasks))
                              : 1;
    if (live_) return split_live(std::move(tasks), wanted);
    for (int level = 0; level < 3 && tasks.size() < wanted; ++level) {
      std::vector<Task> deeper;
      Worker w(ex_, parts_.size());
      for (const Task& t : tasks) {
        Mask occupied;
        replay(w, t.prefix, occupied);
        const int cell = occupied.lowest_clear(ex_.n);
        if (cell == ex_.n) {
          deeper.push_back(t);
        } else {
          for_each_fit(w, occupied, cell, [&](int id, const Mask&) {
            Task d = t;
            d.prefix.push_back(id);
            d.regions_checked = true;  // for_each_fit ran the check for this placement
            deeper.push_back(std::move(d));
          });
        }
        unreplay(w, t.prefix);
      }
      stats_.nodes += w.nodes;
      stats_.placements_tried += w.tried;
      tasks = std::move(deeper);
    }
    return tasks;
  }

  // Symmetry breaking: choose a kind k with one part that every symmetry maps to itself, and
  // keep one placement of k per orbit under the symmetry group. A placement fixed by some
  // symmetries (its stabilizer) keeps those to be checked at the leaves: of the solutions that
  // the stabilizer maps into each other, only the one with the least key is reported. Every
  // class is then found exactly once, and the search space shrinks by about the group's order.
  std::vector<Task> symmetry_breaking_tasks() {
    const auto& syms = ex_.symmetries;
    stats_.symmetries = static_cast<int>(syms.size());
    int best_kind = -1;
    double best_cost = 0;
    std::vector<Task> best;
    for (size_t k = 0; k < ex_.kinds.size(); ++k) {
      if (ex_.kinds[k].members.size() != 1) continue;
      bool fixed = std::all_of(syms.begin(), syms.end(), [&](const detail::BitSymmetry& s) {
        return s.kind_map[k] == int(k);
      });
      if (!fixed) continue;
      std::vector<Task> reps;
      double cost = 0;
      size_t total = 0;
      for (size_t id = 0; id < ex_.placements.size(); ++id) {
        if (ex_.placements[id].kind != int(k)) continue;
        ++total;
        bool representative = true;
        std::vector<int> stabilizer;
        for (size_t s = 0; s < syms.size(); ++s) {
          const Mask image = image_of(masks_[id], syms[s]);
          if (image == masks_[id]) {
            stabilizer.push_back(static_cast<int>(s));
          } else if (image < masks_[id]) {
            representative = false;
            break;
          }
        }
        if (!representative) continue;
        cost += static_cast<double>(stabilizer.size());
        if (stabilizer.size() == 1) stabilizer.clear();  // only the identity: no leaf check
        reps.push_back({{static_cast<int>(id)}, std::move(stabilizer), false, {}});
      }
      // fewest_orbit_representatives: the work is about the root's branches, each a subtree,
      // times the leaf checks its stabilizer asks: the sum of stabilizer orders (Bedlam's X has
      // 2 orbits of 24 placements each: 2 subtrees against 10 to 30 for the other parts).
      // Off, the rule before issue 13: that sum per placement of the kind (ties everywhere
      // when stabilizers are trivial; the first kind wins).
      if (!options_.fewest_orbit_representatives) cost /= std::max<size_t>(total, 1);
      if (best_kind < 0 || cost < best_cost) {
        best_kind = static_cast<int>(k);
        best_cost = cost;
        best = std::move(reps);
        stats_.symmetry_placements_removed = total - best.size();
      }
    }
    if (best_kind >= 0) return best;
    // No part is fixed by every symmetry: check every leaf against the whole group.
    std::vector<int> all(syms.size());
    for (size_t s = 0; s < syms.size(); ++s) all[s] = static_cast<int>(s);
    return {Task{{}, all, false, {}}};
  }

  Mask image_of(const Mask& m, const detail::BitSymmetry& s) const {
    Mask out;
    for (int b = 0; b < ex_.n; ++b) {
      if (m.test(b)) out.set(s.perm[b]);
    }
    return out;
  }

  // ---- The search -------------------------------------------------------------------------

  // Makes the placements of a task's prefix on a fresh worker, and takes them back.
  void replay(Worker& w, const std::vector<int>& prefix, Mask& occupied) {
    for (size_t d = 0; d < prefix.size(); ++d) {
      const int id = prefix[d];
      occupied |= masks_[id];
      --w.remaining[ex_.placements[id].kind];
      w.stack[d] = id;
    }
  }
  void unreplay(Worker& w, const std::vector<int>& prefix) {
    for (int id : prefix) ++w.remaining[ex_.placements[id].kind];
  }

  // ---- The live search --------------------------------------------------------------------

  // A task's state on a fresh worker: its prefix made, its floors set, its live list narrowed
  // from the root's. False when the state is cut (dead cubicle, dead part, walled-off region);
  // the caller then takes the prefix back as for a live one.
  // With a snapshot (the task's live list as the split left it) the narrowing is a copy: a
  // small tree split into hundreds of tasks would otherwise pay a pass over every placement per
  // task, more than the tree itself.
  bool enter_task(Worker& w, const Task& t, Mask& occupied, const Level* snapshot = nullptr) {
    replay(w, t.prefix, occupied);
    if (!t.floor.empty()) w.floor = t.floor;
    const int depth = static_cast<int>(t.prefix.size());
    if (snapshot && !snapshot->begin.empty()) {
      Level& l = w.levels[depth];
      l.begin = snapshot->begin;
      l.masks.assign(snapshot->masks.begin(), snapshot->masks.begin() + snapshot->size());
      l.ids.assign(snapshot->ids.begin(), snapshot->ids.begin() + snapshot->size());
      pad(l);
      return true;  // the split's narrowing cut it or let it live, and checked its regions
    }
    if (!narrow(w, root_, w.levels[depth], occupied)) return false;
    return !options_.check_walled_off_regions || t.regions_checked || regions_fillable(w, occupied);
  }
  void leave_task(Worker& w, const Task& t) {
    unreplay(w, t.prefix);
    std::fill(w.floor.begin(), w.floor.end(), 0u);
  }

  void run_live_task(Worker& w, const Task& t, const Level* snapshot) {
    Mask occupied;
    w.stabilizer = t.stabilizer.empty() ? nullptr : &t.stabilizer;
    if (enter_task(w, t, occupied, snapshot)) {
      dfs_live(w, static_cast<int>(t.prefix.size()), occupied);
    }
    leave_task(w, t);
  }

  // Splits tasks one level at a time, by the live search's own branching, until there are at
  // least `wanted` (or the tree is that small): work from the search's states a few levels
  // down, not from the root, so that the pieces are many and the threads stay balanced.
  // Each task keeps its live list (snapshots_[i] for tasks[i]) while their total stays within
  // kSnapshotEntries; the others narrow from the root when they start.
  static constexpr size_t kSnapshotEntries = size_t{1} << 20;

  std::vector<Task> split_live(std::vector<Task> tasks, size_t wanted) {
    Worker w(ex_, parts_.size());
    std::vector<Level> snaps(tasks.size());
    for (int level = 0; level < 8 && tasks.size() < wanted; ++level) {
      std::vector<Task> deeper;
      std::vector<Level> deeper_snaps;
      size_t kept = 0;  // entries in deeper_snaps
      bool split = false;
      for (size_t i = 0; i < tasks.size(); ++i) {
        const Task& t = tasks[i];
        Mask occupied;
        const int depth = static_cast<int>(t.prefix.size());
        if (!enter_task(w, t, occupied, &snaps[i])) {
          leave_task(w, t);
          continue;  // cut: no task
        }
        if (occupied == full_) {
          deeper.push_back(t);  // a leaf: run as it is
          deeper_snaps.emplace_back();
          leave_task(w, t);
          continue;
        }
        ++w.nodes;  // this state is expanded here; its children are counted when they run
        split = true;
        for_each_child(w, depth, occupied, [&](uint32_t id, const Mask&) {
          Task d = t;
          d.prefix.push_back(static_cast<int>(id));
          d.floor = w.floor;
          d.regions_checked = true;  // for_each_child ran the check for this child
          deeper.push_back(std::move(d));
          Level& snap = deeper_snaps.emplace_back();
          const Level& next = w.levels[depth + 1];
          if (kept + next.size() <= kSnapshotEntries) {
            kept += next.size();
            snap.begin = next.begin;
            snap.masks.assign(next.masks.begin(), next.masks.begin() + next.size());
            snap.ids.assign(next.ids.begin(), next.ids.begin() + next.size());
          }
        });
        leave_task(w, t);
      }
      tasks = std::move(deeper);
      snaps = std::move(deeper_snaps);
      if (!split) break;
    }
    add_counts(w);  // the expanded states and the children cut while splitting
    snapshots_ = std::move(snaps);
    return tasks;
  }

  // Narrows `from` into `to` for the board `occupied` and the worker's remaining and floor:
  // the placements that fit, of kinds with parts left, at or above their kind's floor.
  // Returns false when the state is dead, counting why: a kind with fewer live placements than
  // parts left (dead part), or an empty cubicle that no live placement covers (dead cubicle).
  bool narrow(Worker& w, const Level& from, Level& to, const Mask& occupied) {
    const int kinds = static_cast<int>(ex_.kinds.size());
    if (to.masks.size() < from.size() + kSlack) {
      to.masks.resize(from.size() + kSlack);
      to.ids.resize(from.size() + kSlack);
      to.children.resize(from.size() + kSlack);
    }
    uint32_t n = 0;
    Mask cover;
    if constexpr (W == 1) {
      static_assert(sizeof(Mask) == sizeof(uint64_t));
      if (simd_) return narrow_one_call(w, from, to, occupied);
    }
    for (int k = 0; k < kinds; ++k) {
      to.begin[k] = n;
      const int left = w.remaining[k];
      if (left == 0) continue;
      uint32_t i = from.begin[k];
      const uint32_t end = from.begin[k + 1];
      if (w.floor[k] != 0) {
        i = static_cast<uint32_t>(
            std::lower_bound(from.ids.begin() + i, from.ids.begin() + end, w.floor[k]) -
            from.ids.begin());
      }
      w.tried += end - i;
      Mask* out = to.masks.data();
      uint32_t* out_ids = to.ids.data();
      for (; i < end; ++i) {
        const Mask& m = from.masks[i];
        const bool fits = !m.intersects(occupied);
        out[n] = m;
        out_ids[n] = from.ids[i];
        cover |= m.kept_if(fits);
        n += fits;
      }
      // Dead part: its copies left need as many live placements at least.
      if (n - to.begin[k] < static_cast<uint32_t>(left)) {
        ++w.dead_parts;
        return false;
      }
    }
    to.begin[kinds] = n;
    // Dead cubicle: an empty one no live placement covers.
    if (full_.and_not(occupied).and_not(cover).any()) {
      ++w.dead_cells;
      return false;
    }
    return true;
  }

  // narrow() for one-word boards with AVX2: the same lists and counts, in one call.
  bool narrow_one_call(Worker& w, const Level& from, Level& to, const Mask& occupied) {
    const int kinds = static_cast<int>(ex_.kinds.size());
    Mask cover;
    const int dead = detail::narrow_kinds_avx2(
        reinterpret_cast<const uint64_t*>(from.masks.data()), from.ids.data(), from.begin.data(),
        w.floor.data(), w.remaining.data(), kinds, occupied.w[0],
        reinterpret_cast<uint64_t*>(to.masks.data()), to.ids.data(), to.begin.data(), &cover.w[0],
        &w.tried);
    if (dead < kinds) {
      ++w.dead_parts;
      return false;
    }
    if (full_.and_not(occupied).and_not(cover).any()) {
      ++w.dead_cells;
      return false;
    }
    return true;
  }

  // The sealed-pocket cut, before narrowing (cheap: it looks only around the placement just
  // made): an empty cubicle next to it with no empty neighbour, or two such cubicles sealed in
  // together, when every part is larger. Narrowing would find them dead too, at the cost of a
  // pass over the live list.
  __attribute__((always_inline)) bool sealed_pocket(Worker& w, uint32_t id, const Mask& occupied) {
    if (!options_.sealed_pocket_cut || smallest_part_ < 2) return false;
    const Mask empty = full_.and_not(occupied);
    Mask around = halo_[id] & empty;
    while (around.any()) {
      const int b = around.lowest();
      around.w[b >> 6] &= ~(uint64_t{1} << (b & 63));
      const Mask open = neighbours_[b] & empty;
      if (!open.any()) {
        ++w.sealed_pockets;
        return true;
      }
      if (smallest_part_ > 2 && single_bit(open)) {
        const int c = open.lowest();
        Mask beyond = neighbours_[c] & empty;
        beyond.w[b >> 6] &= ~(uint64_t{1} << (b & 63));
        if (!beyond.any()) {
          ++w.sealed_pockets;
          return true;
        }
      }
    }
    return false;
  }

  static bool single_bit(const Mask& m) {
    int words = 0;
    bool one = true;
    for (int k = 0; k < W; ++k) {
      words += m.w[k] != 0;
      one &= (m.w[k] & (m.w[k] - 1)) == 0;
    }
    return words == 1 && one;
  }

  // The number of live placements covering each cubicle, in bit slices saturating at
  // detail::kCountCap.
  void count_cover(Level& l) const {
    if constexpr (W == 1) {
      if (simd_) {
        uint64_t out[detail::kCountSlices + 1];
        detail::count_cover_avx2(reinterpret_cast<const uint64_t*>(l.masks.data()), l.size(), out);
        for (int s = 0; s < detail::kCountSlices; ++s) l.slice[s].w[0] = out[s];
        l.sat.w[0] = out[detail::kCountSlices];
        return;
      }
    }
    Mask c[detail::kCountSlices], sat;
    const uint32_t n = l.size();
    for (uint32_t i = 0; i < n; ++i) {
      Mask carry = l.masks[i];
      for (int s = 0; s < detail::kCountSlices; ++s) {
        const Mask next = c[s] & carry;
        c[s] ^= carry;
        carry = next;
      }
      sat |= carry;
    }
    for (int s = 0; s < detail::kCountSlices; ++s) l.slice[s] = c[s];
    l.sat = sat;
  }

  // What a node branches on: an empty cubicle (cell >= 0) or a kind (kind >= 0).
  struct Choice {
    int cell = -1;
    int kind = -1;
  };

  // The item with the fewest live options: the cubicle covered by the fewest live placements
  // (ties: the lowest bit, so the static order of optimisation 4 breaks them), or a part whose
  // live placements times copies left are fewer still. Without fewest_live_options, the lowest
  // empty cubicle (the source's rule, in the static order).
  Choice choose(Worker& w, Level& l, const Mask& occupied) {
    const Mask empty = full_.and_not(occupied);
    if (!fewest_) return {empty.lowest(), -1};
    count_cover(l);
    // Least count first by its high slice, then down: the candidates shrink to the minimum.
    // Counts are exact below 16 (kCountCap), or below 8 without exact_counts_to_16 (the top
    // slice then counts as saturated).
    const int slices = options_.exact_counts_to_16 ? detail::kCountSlices : 3;
    const Mask sat = slices == detail::kCountSlices ? l.sat : l.sat | l.slice[3];
    Mask cand = empty.and_not(sat);
    int best = 0;
    if (!cand.any()) {
      cand = empty;
      best = 1 << slices;
    } else {
      for (int s = slices - 1; s >= 0; --s) {
        const Mask t = cand.and_not(l.slice[s]);
        if (t.any()) {
          cand = t;
        } else {
          best += 1 << s;
        }
      }
    }
    Choice c{cand.lowest(), -1};
    if (options_.branch_on_parts) {
      for (size_t k = 0; k < ex_.kinds.size(); ++k) {
        const int left = w.remaining[k];
        if (left == 0) continue;
        const int64_t options = int64_t{left} * (l.begin[k + 1] - l.begin[k]);
        if (options < best) {
          best = static_cast<int>(options);
          c = {-1, static_cast<int>(k)};
        }
      }
      if (c.kind >= 0) ++w.part_branches;
    }
    return c;
  }

  // Calls f(id, next) for every child of the node at depth (its live list in levels[depth])
  // that survives the cuts; the child's live list is then in levels[depth + 1], and the worker's
  // remaining and floor are the child's during the call.
  template <typename F>
  void for_each_child(Worker& w, int depth, const Mask& occupied, F&& f) {
    Level& here = w.levels[depth];
    Level& next = w.levels[depth + 1];
    const Choice c = choose(w, here, occupied);
    const int kinds = static_cast<int>(ex_.kinds.size());
    const int k_begin = c.kind >= 0 ? c.kind : 0;
    const int k_end = c.kind >= 0 ? c.kind + 1 : kinds;
    // The children: the live placements covering the cubicle (collected without branches:
    // which ones do is not predictable), or all of the kind's.
    uint32_t* const children = here.children.data();
    // One child: placement here[i], of kind k. Returns false when the search stops.
    auto child = [&](int k, uint32_t i) {
      const Mask next_occupied = occupied | here.masks[i];
      const uint32_t id = here.ids[i];
      const uint32_t saved_floor = w.floor[k];
      --w.remaining[k];
      if (c.kind >= 0) w.floor[k] = id + 1;
      if (!sealed_pocket(w, id, next_occupied) && narrow(w, here, next, next_occupied) &&
          (!options_.check_walled_off_regions || regions_fillable(w, next_occupied))) {
        f(id, next_occupied);
      }
      w.floor[k] = saved_floor;
      ++w.remaining[k];
      return !stop_.load(std::memory_order_relaxed);
    };
    // With AVX2, the children of every kind are collected in one pass over the whole list (a
    // cubicle's few live placements among a long list: groups without one cost a test) and
    // taken in list order, which is kind by kind as below.
    if (c.cell >= 0 && W == 1 && simd_) {
      const uint32_t n = detail::covering_sparse_avx2(
          reinterpret_cast<const uint64_t*>(here.masks.data()), here.size(), c.cell, children);
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t i = children[j];
        if (!child(kind_of_[here.ids[i]], i)) return;
      }
      return;
    }
    for (int k = k_begin; k < k_end; ++k) {
      const uint32_t begin = here.begin[k], end = here.begin[k + 1];
      uint32_t n = 0;
      if (c.cell >= 0) {
        const int word = c.cell >> 6, bit = c.cell & 63;
        for (uint32_t i = begin; i < end; ++i) {
          children[n] = i;
          n += here.masks[i].w[word] >> bit & 1;
        }
      } else {
        for (uint32_t i = begin; i < end; ++i) children[n++] = i;
      }
      for (uint32_t j = 0; j < n; ++j) {
        if (!child(k, children[j])) return;
      }
    }
  }

  void dfs_live(Worker& w, int depth, const Mask& occupied) {
    ++w.nodes;
    if (budget_ != 0 && w.nodes > budget_) {  // the small-tree trial ran over
      stop_.store(true);
      return;
    }
    if (++w.unflushed_nodes >= kPollInterval) poll(w);
    if (occupied == full_) {
      leaf(w, depth);
      return;
    }
#ifdef SOMAPLAN_BIT_COLUMNS
    if constexpr (W == 1) {
      if (columns_ && w.levels[depth].size() <= detail::kColumnEntries) {
        columns_subtree(w, depth, occupied);
        return;
      }
    }
#endif
    for_each_child(w, depth, occupied, [&](uint32_t id, const Mask& next) {
      w.stack[depth] = static_cast<int>(id);
      dfs_live(w, depth + 1, next);
    });
  }

  // ---- Bit columns (options.bit_columns) ---------------------------------------------------
  //
  // Live lists halve at about every level, so narrowing a parent's list for each child costs a
  // pass over the list per child (and a count_cover pass and a search for the children per
  // node). Once a node's list has at most kColumnEntries entries, its subtree is searched on
  // the list's columns instead: col[x] is the set of entries covering cubicle x, kind[k] those
  // of kind k, transposed once for the subtree. A descendant's live list is a subset S of the
  // entries (one 256-bit register): a child's is S minus the columns of the placement's
  // cubicles (and of its kind when its last copy is placed, and of the entries below the floor
  // when branching on a part). Cover counts are popcounts of col[x] & S, a dead cubicle an
  // empty col[x] & S, a dead part a kind with too few entries in S. Entries keep the list's
  // order, so the choices, the children's order, the cuts and the mems (the entries a list
  // narrowing would read) are those of the lists: the same tree.

#ifdef SOMAPLAN_BIT_COLUMNS
  void columns_subtree(Worker& w, int depth, const Mask& occupied) {
    const int kinds = static_cast<int>(ex_.kinds.size());
    if (w.columns.empty()) {
      w.columns.resize(1);
      w.kind_count.assign(w.levels.size() * kinds + kinds, 0);
    }
    ++w.column_subtrees;
    Columns& u = w.columns[0];
    const Level& l = w.levels[depth];
    const uint32_t n = l.size();
    u.masks = reinterpret_cast<const uint64_t*>(l.masks.data());
    u.ids = l.ids.data();
    detail::transpose_columns_avx2(u.masks, n, &u.col[0][0]);
    uint32_t* cnt = &w.kind_count[static_cast<size_t>(depth) * kinds];
    uint64_t kinds_left = 0;
    for (int k = 0; k < kinds; ++k) {
      const uint32_t b = l.begin[k], e = l.begin[k + 1];
      range_bits(b, e, u.kind[k]);
      u.kind[k][detail::kColumnWords] = 0;
      u.kind_words[k][0] =
          static_cast<uint8_t>(std::min<uint32_t>(b / 64, detail::kColumnWords - 1));
      u.kind_words[k][1] = static_cast<uint8_t>(b < e ? (e - 1) / 64 + 1 : b / 64);
      cnt[k] = e - b;
      if (w.remaining[k] > 0) kinds_left |= uint64_t{1} << k;
    }
    alignas(32) uint64_t all[detail::kColumnWords];
    range_bits(0, n, all);
    // Every node below passed the dead-cubicle test; this one did unless it is the root.
    uint64_t cover = 0;
    for (uint32_t i = 0; i < n; ++i) cover |= u.masks[i];
    const int least = (full_.w[0] & ~occupied.w[0] & ~cover) == 0 ? 1 : 0;
    // Words in use: the entries' sets are no wider (later words of the columns are stale,
    // and every set is ANDed with the live one, whose later words are zero).
    switch ((n + 63) / 64) {
      case 0:
      case 1:
        return columns_expand<1>(w, depth, occupied.w[0], all, kinds_left, least);
      case 2:
        return columns_expand<2>(w, depth, occupied.w[0], all, kinds_left, least);
      case 3:
        return columns_expand<3>(w, depth, occupied.w[0], all, kinds_left, least);
      case 4:
        return columns_expand<4>(w, depth, occupied.w[0], all, kinds_left, least);
      case 5:
      case 6:
        return columns_expand<6>(w, depth, occupied.w[0], all, kinds_left, least);
      case 7:
      case 8:
        return columns_expand<8>(w, depth, occupied.w[0], all, kinds_left, least);
      default:
        return columns_expand<12>(w, depth, occupied.w[0], all, kinds_left, least);
    }
  }

  // Bits [b, e) of a kColumnWords-word set.
  static void range_bits(uint32_t b, uint32_t e, uint64_t* out, int words = detail::kColumnWords) {
    for (uint32_t wd = 0; wd < static_cast<uint32_t>(words); ++wd) {
      const uint32_t lo = std::max(b, 64 * wd), hi = std::min(e, 64 * wd + 64);
      out[wd] = lo >= hi ? 0
                         : (hi - lo == 64 ? ~uint64_t{0} : ((uint64_t{1} << (hi - lo)) - 1))
                               << (lo - 64 * wd);
    }
  }

  // The number of entries in a & b, and whether there is one, for sets of Words words (read
  // in whole registers of four: words up to the next multiple of four must be readable, and
  // zero in one of them).
  template <int Words>
  __attribute__((target("avx2,popcnt,bmi"))) static int count_and(const uint64_t* a,
                                                                  const uint64_t* b) {
    if constexpr (Words <= 4) {
      int c = 0;
      for (int i = 0; i < Words; ++i) c += std::popcount(a[i] & b[i]);
      return c;
    } else {
      // Whole registers: the bytes' bit counts by nibble lookup (Mula), summed once.
      const __m256i lookup = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4, 0, 1,
                                              1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
      const __m256i low = _mm256_set1_epi8(0x0f);
      __m256i bytes = _mm256_setzero_si256();
      for (int r = 0; r < (Words + 3) / 4; ++r) {
        const __m256i x = _mm256_and_si256(load256(a + 4 * r), load256(b + 4 * r));
        bytes = _mm256_add_epi8(bytes, _mm256_shuffle_epi8(lookup, _mm256_and_si256(x, low)));
        bytes = _mm256_add_epi8(
            bytes, _mm256_shuffle_epi8(lookup, _mm256_and_si256(_mm256_srli_epi16(x, 4), low)));
      }
      const __m256i sums = _mm256_sad_epu8(bytes, _mm256_setzero_si256());
      const __m128i h =
          _mm_add_epi64(_mm256_castsi256_si128(sums), _mm256_extracti128_si256(sums, 1));
      return static_cast<int>(_mm_cvtsi128_si64(h) + _mm_extract_epi64(h, 1));
    }
  }
  template <int Words>
  __attribute__((target("avx2,popcnt,bmi"))) static bool meets(const uint64_t* a,
                                                               const uint64_t* b) {
    __m256i any = _mm256_and_si256(load256(a), load256(b));
    for (int r = 1; r < (Words + 3) / 4; ++r) {
      any = _mm256_or_si256(any, _mm256_and_si256(load256(a + 4 * r), load256(b + 4 * r)));
    }
    return !_mm256_testz_si256(any, any);
  }
  __attribute__((target("avx2"))) static __m256i load256(const uint64_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  }

  template <int Words>
  __attribute__((target("avx2,popcnt,bmi"))) void columns_node(Worker& w, int depth,
                                                               uint64_t occupied,
                                                               const uint64_t* live,
                                                               uint64_t kinds_left) {
    ++w.nodes;
    if (budget_ != 0 && w.nodes > budget_) {  // the small-tree trial ran over
      stop_.store(true);
      return;
    }
    if (++w.unflushed_nodes >= kPollInterval) poll(w);
    if (occupied == full_.w[0]) {
      leaf(w, depth);
      return;
    }
    columns_expand<Words>(w, depth, occupied, live, kinds_left, 1);
  }

  // The node at depth with live set `live`: choose as choose() does, then each child as
  // for_each_child() and narrow() would, on the columns. kinds_left: the kinds with parts left.
  // least: no empty cubicle has fewer live entries (1 when the node passed the dead-cubicle
  // test), so the search for the fewest may stop there. Words: the words of the sets in use.
  template <int Words>
  __attribute__((target("avx2,popcnt,bmi"))) void columns_expand(Worker& w, int depth,
                                                                 uint64_t occupied,
                                                                 const uint64_t* live,
                                                                 uint64_t kinds_left, int least) {
    const Columns& u = w.columns[0];
    const int kinds = static_cast<int>(ex_.kinds.size());
    const uint32_t* cnt = &w.kind_count[static_cast<size_t>(depth) * kinds];
    uint32_t* next_cnt = &w.kind_count[static_cast<size_t>(depth + 1) * kinds];
    const uint64_t full = full_.w[0];
    const uint64_t empty = full & ~occupied;
    int cell = -1, kind = -1;
    if (!fewest_) {
      cell = std::countr_zero(empty);
    } else {
      const int cap = options_.exact_counts_to_16 ? detail::kCountCap : detail::kCountCap / 2;
      // The lowest empty cubicle first, its count capped; then a later one wins only with
      // fewer (so below the cap: no cap needed, and ties keep the lowest).
      cell = std::countr_zero(empty);
      int best = std::min(cap, count_and<Words>(u.col[cell], live));
      for (uint64_t e = best <= least ? 0 : empty & (empty - 1); e; e &= e - 1) {
        const int x = std::countr_zero(e);
        const int v = count_and<Words>(u.col[x], live);
        if (v < best) {
          best = v;
          cell = x;
          if (v <= least) break;
        }
      }
      if (options_.branch_on_parts) {
        for (uint64_t ks = kinds_left; ks; ks &= ks - 1) {
          const int k = std::countr_zero(ks);
          const int64_t options = int64_t{w.remaining[k]} * cnt[k];
          if (options < best) {
            best = static_cast<int>(options);
            kind = k;
          }
        }
        if (kind >= 0) {
          cell = -1;
          ++w.part_branches;
        }
      }
    }
    const uint64_t* from = cell >= 0 ? u.col[cell] : u.kind[kind];
    uint64_t children[Words];
    uint32_t words = 0;  // the words with a child (a few children among up to 768 entries)
    for (int i = 0; i < Words; ++i) {
      children[i] = from[i] & live[i];
      words |= static_cast<uint32_t>(children[i] != 0) << i;
    }
    for (; words; words &= words - 1) {
      const int wd = std::countr_zero(words);
      for (uint64_t b = children[wd]; b; b &= b - 1) {
        const uint32_t i = 64 * wd + std::countr_zero(b);
        const uint32_t id = u.ids[i];
        const int k = kind_of_[id];
        const uint64_t m = u.masks[i];
        Mask next;
        next.w[0] = occupied | m;
        const uint32_t saved_floor = w.floor[k];
        --w.remaining[k];
        if (kind >= 0) w.floor[k] = id + 1;
        if (!sealed_pocket(w, id, next)) {
          // The child's live set: S minus every entry meeting the placement, ...
          uint64_t kill[Words] = {};
          for (uint64_t c = m; c; c &= c - 1) {
            const uint64_t* col = u.col[std::countr_zero(c)];
            for (int j = 0; j < Words; ++j) kill[j] |= col[j];
          }
          // ... minus its kind when no copy is left, ...
          uint64_t next_kinds = kinds_left;
          if (w.remaining[k] == 0) {
            next_kinds &= ~(uint64_t{1} << k);
            for (int j = 0; j < Words; ++j) kill[j] |= u.kind[k][j];
          }
          // ... minus, for a part branch, the kind's entries up to this one (the floor).
          uint32_t below_floor = 0;  // live entries of the kind it drops
          if (kind >= 0) {
            uint64_t below[Words];
            range_bits(0, i + 1, below, Words);
            for (int j = 0; j < Words; ++j) {
              below[j] &= u.kind[k][j];
              kill[j] |= below[j];
              below_floor += std::popcount(live[j] & below[j]);
            }
          }
          alignas(32) uint64_t live2[detail::kColumnWords + 4];
          for (int j = 0; j < Words; ++j) live2[j] = live[j] & ~kill[j];
          for (int j = Words; j < (Words + 4) / 4 * 4; ++j) live2[j] = 0;
          // Dead part, in kind order as narrow() finds it (mems: what it would have read).
          bool dead = false;
          uint64_t read = 0;
          for (uint64_t ks = next_kinds; ks; ks &= ks - 1) {
            const int k2 = std::countr_zero(ks);
            uint32_t r = cnt[k2];
            if (k2 == k) r -= below_floor;
            read += r;
            // Two words without a test (a kind's entries rarely span more; the second may be
            // the zero one past the end), then any others.
            const int j0 = u.kind_words[k2][0];
            uint32_t c2 = std::popcount(live2[j0] & u.kind[k2][j0]) +
                          std::popcount(live2[j0 + 1] & u.kind[k2][j0 + 1]);
            for (int j = j0 + 2, end = std::min<int>(Words, u.kind_words[k2][1]); j < end; ++j) {
              c2 += std::popcount(live2[j] & u.kind[k2][j]);
            }
            next_cnt[k2] = c2;
            if (c2 < static_cast<uint32_t>(w.remaining[k2])) {
              dead = true;
              break;
            }
          }
          w.tried += read;
          if (dead) {
            ++w.dead_parts;
          } else {
            // The cubicles next to the placement first: a dead one is most often there.
            const uint64_t left = full & ~next.w[0];
            const uint64_t near = left & halo_[id].w[0];
            for (uint64_t e = near; e; e &= e - 1) {
              if (!meets<Words>(u.col[std::countr_zero(e)], live2)) {
                dead = true;
                break;
              }
            }
            for (uint64_t e = dead ? 0 : left & ~near; e; e &= e - 1) {
              if (!meets<Words>(u.col[std::countr_zero(e)], live2)) {
                dead = true;
                break;
              }
            }
            if (dead) ++w.dead_cells;
          }
          if (!dead && (!options_.check_walled_off_regions || regions_fillable(w, next))) {
            w.stack[depth] = static_cast<int>(id);
            // The child's set may have emptied its last words: a narrower search below.
            int used = Words;
            while (used > 1 && live2[used - 1] == 0) --used;
            if (Words > 4 && used <= 4) {
              columns_node<4>(w, depth + 1, next.w[0], live2, next_kinds);
            } else if (Words > 8 && used <= 8) {
              columns_node<8>(w, depth + 1, next.w[0], live2, next_kinds);
            } else {
              columns_node<Words>(w, depth + 1, next.w[0], live2, next_kinds);
            }
          }
        }
        w.floor[k] = saved_floor;
        ++w.remaining[k];
        if (stop_.load(std::memory_order_relaxed)) return;
      }
    }
  }

#endif  // SOMAPLAN_BIT_COLUMNS

  // ---- The source's search ----------------------------------------------------------------

  void run_task(Worker& w, const Task& t) {
    Mask occupied;
    replay(w, t.prefix, occupied);
    w.stabilizer = t.stabilizer.empty() ? nullptr : &t.stabilizer;
    if (!options_.check_walled_off_regions || t.regions_checked || regions_fillable(w, occupied)) {
      dfs(w, occupied, static_cast<int>(t.prefix.size()));
    }
    unreplay(w, t.prefix);
  }

  // Calls f(id, next) for every placement that fits at cell and survives pruning.
  template <typename F>
  void for_each_fit(Worker& w, const Mask& occupied, int cell, F&& f) {
    const int kinds = static_cast<int>(ex_.kinds.size());
    for (int k = 0; k < kinds; ++k) {
      if (w.remaining[k] == 0) continue;
      const uint32_t end = anchor_[cell * kinds + k + 1];
      for (uint32_t id = anchor_[cell * kinds + k]; id < end; ++id) {
        ++w.tried;
        if (masks_[id].intersects(occupied)) continue;
        const Mask next = occupied | masks_[id];
        --w.remaining[k];
        ++w.nodes;
        const bool alive = !options_.check_walled_off_regions || regions_fillable(w, next);
        if (alive) f(static_cast<int>(id), next);
        ++w.remaining[k];
        if (stop_.load(std::memory_order_relaxed)) return;
      }
    }
  }

  void dfs(Worker& w, const Mask& occupied, int depth) {
    if (++w.unflushed_nodes >= kPollInterval) poll(w);
    const int cell = occupied.lowest_clear(ex_.n);
    if (cell == ex_.n) {
      leaf(w, depth);
      return;
    }
    for_each_fit(w, occupied, cell, [&](int id, const Mask& next) {
      w.stack[depth] = id;
      dfs(w, next, depth + 1);
    });
  }

  // Optimisation 3 (walled-off regions): the empty cubicles split into face-connected regions;
  // each must be fillable by some sub-multiset of the parts left, so its size must be a subset
  // sum of their sizes. (The source's rule, "divisible by four" once the three-cubie vee is in,
  // is the special case for the Soma set.) One region is always fillable by this measure: its
  // size is the total volume left.
  bool regions_fillable(Worker& w, const Mask& occupied) {
    ++w.region_checks;
    Mask empty = full_.and_not(occupied);
    if (!empty.any()) return true;
    Mask region = flood(empty.lowest(), empty);
    if (region == empty) return true;
    Sums sums;
    sums.set(0);
    for (size_t k = 0; k < ex_.kinds.size(); ++k) {
      for (int i = 0; i < w.remaining[k]; ++i) sums |= sums << ex_.kinds[k].size;
    }
    for (;;) {
      if (!sums.test(region.count())) {
        ++w.region_prunes;
        return false;
      }
      empty = empty.and_not(region);
      if (!empty.any()) return true;
      region = flood(empty.lowest(), empty);
    }
  }

  Mask flood(int seed, const Mask& empty) const {
    Mask region, frontier;
    region.set(seed);
    frontier.set(seed);
    while (frontier.any()) {
      const int b = frontier.lowest();
      frontier.w[b >> 6] &= ~(uint64_t{1} << (b & 63));
      const Mask grown = (neighbours_[b] & empty).and_not(region);
      region |= grown;
      frontier |= grown;
    }
    return region;
  }

  void leaf(Worker& w, int depth) {
    if (w.stabilizer && !least_under_stabilizer(w, depth)) return;
    if (expand_orbits_) {
      expand_orbit(w, depth);
      return;
    }
    ++w.solutions;
    if (control_) control_->solutions.fetch_add(1, std::memory_order_relaxed);
    if (mode_ == SolveMode::count) return;
    if (sink_) {
      Solution s = to_solution(w, depth);
      bool go_on;
      if (options_.concurrent_sink) {
        go_on = !stop_.load() && sink_(s);
      } else {
        std::lock_guard<std::mutex> lock(sink_mutex_);
        go_on = !stop_.load() && sink_(s);
      }
      if (!go_on) stop_.store(true);
    }
    if (mode_ == SolveMode::first) stop_.store(true);
  }

  // Labels per cubicle (kind, copy rank by first appearance) after mapping by a symmetry. When
  // every kind has one part the kind alone is the label. Allocation-free after warm-up: this
  // runs |G| times per class in orbit expansion.
  void labels(const Worker& w, int depth, const detail::BitSymmetry* s, std::vector<int>& out) {
    out.resize(ex_.n);
    if (all_kinds_single_) {
      for (int d = 0; d < depth; ++d) {
        const detail::PlacementInfo& p = ex_.placements[w.stack[d]];
        const int k = s ? s->kind_map[p.kind] : p.kind;
        for (int b : p.bits) out[s ? s->perm[b] : b] = k;
      }
      return;
    }
    thread_local std::vector<int> owner, rank, seen;
    owner.resize(ex_.n);
    for (int d = 0; d < depth; ++d) {
      for (int b : ex_.placements[w.stack[d]].bits) owner[s ? s->perm[b] : b] = d;
    }
    rank.assign(depth, -1);
    seen.assign(ex_.kinds.size(), 0);
    for (int b = 0; b < ex_.n; ++b) {
      const int d = owner[b];
      int k = ex_.placements[w.stack[d]].kind;
      if (s) k = s->kind_map[k];
      if (rank[d] < 0) rank[d] = seen[k]++;
      out[b] = k * 1024 + rank[d];
    }
  }

  bool least_under_stabilizer(const Worker& w, int depth) {
    thread_local std::vector<int> key, image;
    labels(w, depth, nullptr, key);
    for (int s : *w.stabilizer) {
      labels(w, depth, &ex_.symmetries[s], image);
      if (image < key) return false;
    }
    return true;
  }

  // Reports every distinct image of the class representative on the stack. Images under
  // symmetries that fix the representative coincide; they are reported once.
  void expand_orbit(Worker& w, int depth) {
    thread_local std::vector<std::vector<int>> keys;
    keys.resize(ex_.symmetries.size());
    for (size_t s = 0; s < ex_.symmetries.size(); ++s) {
      labels(w, depth, &ex_.symmetries[s], keys[s]);
    }
    for (size_t s = 0; s < ex_.symmetries.size(); ++s) {
      bool repeated = false;
      for (size_t t = 0; t < s && !repeated; ++t) repeated = keys[t] == keys[s];
      if (repeated) continue;
      ++w.solutions;
      if (control_) control_->solutions.fetch_add(1, std::memory_order_relaxed);
      if (mode_ == SolveMode::count || !sink_) continue;
      Solution image = to_solution(w, depth, &ex_.symmetries[s]);
      std::unique_lock<std::mutex> lock(sink_mutex_, std::defer_lock);
      if (!options_.concurrent_sink) lock.lock();
      if (stop_.load() || !sink_(image)) {
        stop_.store(true);
        return;
      }
    }
  }

  // The solution on the stack as reported: mapped by sym when given (orbit expansion).
  Solution to_solution(const Worker& w, int depth, const detail::BitSymmetry* sym = nullptr) const {
    Solution s;
    s.parts.resize(parts_.size());
    std::vector<int> used(ex_.kinds.size(), 0);
    for (int d = 0; d < depth; ++d) {
      const detail::PlacementInfo& p = ex_.placements[w.stack[d]];
      const int kind = sym ? sym->kind_map[p.kind] : p.kind;
      const int orientation = sym ? sym->orientation_map[p.kind][p.orientation] : p.orientation;
      const detail::KindOrientation& ko = ex_.orientations[kind][orientation];
      const int copy = used[kind]++;
      PlacedPart& out = s.parts[ex_.kinds[kind].members[copy]];
      out.part = ex_.kinds[kind].members[copy];
      out.orientation = ko.member_orientation[copy];
      out.rotation = ko.member_rotation[copy];
      for (int b : p.bits) out.cells.push_back(ex_.cell_of_bit[sym ? sym->perm[b] : b]);
      std::sort(out.cells.begin(), out.cells.end());
    }
    return s;
  }

  void poll(Worker& w) {
    if (control_) {
      control_->nodes.fetch_add(w.unflushed_nodes, std::memory_order_relaxed);
      if (control_->cancel.load(std::memory_order_relaxed) ||
          (control_->should_stop && control_->should_stop())) {
        cancelled_.store(true);
        stop_.store(true);
      }
    }
    w.unflushed_nodes = 0;
  }

  const Expansion& ex_;
  const Shape& target_;
  const PartSet& parts_;
  SolveMode mode_;
  bool expand_orbits_ = false;
  bool all_kinds_single_ = false;
  const SolverOptions& options_;
  SolveControl* control_;
  const SolutionSink& sink_;

  bool live_ = false;             // the live search (options.live_placements)
  bool fewest_ = false;           // ... branching on the fewest live options
  bool simd_ = false;             // ... narrowing with AVX2 (one-word boards)
  bool columns_ = false;          // ... and short lists' subtrees on bit columns
  Level root_;                    // the live list of the empty board
  std::vector<Level> snapshots_;  // per task of the live split: its live list, or none
  uint64_t budget_ = 0;           // nodes allowed during the small-tree trial; 0 = no limit
  std::vector<Mask> halo_;        // per placement: the cubicles face-adjacent to it, outside it
  int smallest_part_ = 0;         // cubies in the smallest part

  Mask full_;
  std::vector<Mask> masks_;       // per placement
  std::vector<int> kind_of_;      // per placement
  std::vector<uint32_t> anchor_;  // see constructor
  std::vector<Mask> neighbours_;  // per cubicle
  std::atomic<bool> stop_{false};
  std::atomic<bool> cancelled_{false};
  std::mutex sink_mutex_;
  SolveStats stats_;
};

template <int W>
SolveStats run_search(const Expansion& ex, const Shape& target, const PartSet& parts,
                      SolveMode mode, const SolverOptions& options, SolveControl* control,
                      const SolutionSink& sink) {
  Search<W> search(ex, target, parts, mode, options, control, sink);
  return search.run();
}

}  // namespace

SolverOptions source_search_options() {
  SolverOptions o;
  o.live_placements = false;
  o.check_walled_off_regions = true;
  o.fewest_alternatives_first = true;
  o.simd = false;
  o.fewest_orbit_representatives = false;
  return o;
}

SolveStats solve(const Shape& target, const PartSet& parts, SolveMode mode,
                 const SolverOptions& options, SolveControl* control, const SolutionSink& sink) {
  const Cells cells = sorted(target.cells);
  if (cells.empty()) throw InputError("empty_shape", "", "the target has no cells");
  if (cells.size() != target.cells.size()) {
    throw InputError("duplicate_cell", "", "the target lists a cell twice");
  }
  if (static_cast<int>(cells.size()) > kDefaultMaxCells) {
    throw InputError("shape_too_large", "",
                     "the target has " + std::to_string(cells.size()) +
                         " cells; the solver's limit is " + std::to_string(kDefaultMaxCells));
  }
  size_t cubies = 0;
  for (const Part& p : parts) cubies += p.cells.size();
  if (cubies != cells.size()) {
    throw InputError("volume_mismatch", "",
                     "the target has " + std::to_string(cells.size()) +
                         " cells but the parts have " + std::to_string(cubies) + " cubies in all");
  }
  const bool orbit_images = mode == SolveMode::all && options.expand_orbits &&
                            !options.allow_orientation && static_cast<bool>(sink);
  const Expansion ex = detail::expand(target, parts, options, orbit_images);
  const int n = ex.n;
  if (n <= 64 && options.one_word_fast_path)
    return run_search<1>(ex, target, parts, mode, options, control, sink);
  if (n <= 128) return run_search<2>(ex, target, parts, mode, options, control, sink);
  if (n <= 256) return run_search<4>(ex, target, parts, mode, options, control, sink);
  return run_search<8>(ex, target, parts, mode, options, control, sink);
}

}  // namespace somaplan
