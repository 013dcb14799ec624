// The general solution finder (solver.h).
//
// Search state, explicit and small (one per thread): the board `occupied` (a bitmask of filled
// cubicles), `remaining[k]` parts of each kind still to place, and the stack of placements made.
// A node fills the lowest-numbered empty cubicle with each placement anchored there whose kind is
// still available and whose cubicles are empty. Work is counted in nodes (placements made) and
// mems (placement-fit tests).
#include <algorithm>
#include <bitset>
#include <cassert>
#include <chrono>
#include <mutex>
#include <thread>

#include "bitmask.h"
#include "placements.h"
#include "somaplan/core/errors.h"
#include "somaplan/solve/solver.h"

namespace somaplan {

namespace {

using detail::Bitmask;
using detail::Expansion;

constexpr int kPollInterval = 4096;  // nodes between looks at the cancel flag

// Subset sums of the parts left: bit s is set when some sub-multiset has s cubies in all.
using Sums = std::bitset<kDefaultMaxCells + 1>;

// A unit of parallel work: a prefix of placements from the root, and for symmetry breaking the
// symmetries that fix that prefix's first placement (the residual group left to check at leaves).
struct Task {
  std::vector<int> prefix;
  std::vector<int> stabilizer;   // indices into Expansion::symmetries; empty = no leaf check
  bool regions_checked = false;  // its last placement passed the walled-off region check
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
  }

  SolveStats run() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<Task> tasks = root_tasks();
    int threads = std::max(1, options_.threads);
    if (mode_ == SolveMode::first) threads = 1;
    threads = std::min<int>(threads, static_cast<int>(tasks.size()));
    std::atomic<size_t> next{0};
    std::vector<Worker> workers(std::max(threads, 1), Worker(ex_));
    auto work = [&](Worker& w) {
      for (size_t t; (t = next.fetch_add(1)) < tasks.size() && !stop_.load();) {
        run_task(w, tasks[t]);
      }
      poll(w);  // the last nodes' count, and the final look at the cancel flag
    };
    if (threads <= 1) {
      work(workers[0]);
    } else {
      std::vector<std::thread> pool;
      for (int i = 0; i < threads; ++i) pool.emplace_back(work, std::ref(workers[i]));
      for (auto& t : pool) t.join();
    }
    for (const Worker& w : workers) {
      stats_.nodes += w.nodes;
      stats_.placements_tried += w.tried;
      stats_.region_checks += w.region_checks;
      stats_.region_prunes += w.region_prunes;
      stats_.solutions += w.solutions;
    }
    stats_.placements = ex_.placements.size();
    stats_.rotations_removed = ex_.rotations_removed;
    stats_.sticking_up_orientations = ex_.sticking_up_orientations;
    stats_.cancelled = cancelled_.load();
    stats_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats_;
  }

 private:
  // One per thread, each on its own cache lines: the counters change at every node, and two
  // workers sharing a line made two threads slower than one.
  struct alignas(64) Worker {
    explicit Worker(const Expansion& ex)
        : remaining(ex.kinds.size()), stack(static_cast<size_t>(ex.n) + 1, -1) {
      for (size_t k = 0; k < ex.kinds.size(); ++k) {
        remaining[k] = static_cast<int>(ex.kinds[k].members.size());
      }
    }
    std::vector<int> remaining;  // parts left per kind
    std::vector<int> stack;      // placement index per depth
    const std::vector<int>* stabilizer = nullptr;
    uint64_t nodes = 0, tried = 0, region_checks = 0, region_prunes = 0, solutions = 0;
    uint64_t unflushed_nodes = 0;
  };

  // ---- Root tasks -------------------------------------------------------------------------

  std::vector<Task> root_tasks() {
    std::vector<Task> tasks;
    if ((mode_ == SolveMode::distinct || expand_orbits_) && ex_.symmetries.size() > 1) {
      tasks = symmetry_breaking_tasks();
    } else {
      tasks.push_back({});
    }
    // Split further until both cores have enough pieces to balance (one level at a time).
    const size_t wanted = options_.threads > 1 && mode_ != SolveMode::first ? 64 : 1;
    for (int level = 0; level < 3 && tasks.size() < wanted; ++level) {
      std::vector<Task> deeper;
      Worker w(ex_);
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
        reps.push_back({{static_cast<int>(id)}, std::move(stabilizer)});
      }
      // Work ~ (sum of stabilizer orders over representatives) / placements of the kind.
      cost /= std::max<size_t>(total, 1);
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
    return {Task{{}, all}};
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
      {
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
      std::lock_guard<std::mutex> lock(sink_mutex_);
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

  Mask full_;
  std::vector<Mask> masks_;       // per placement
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
  if (n <= 64) return run_search<1>(ex, target, parts, mode, options, control, sink);
  if (n <= 128) return run_search<2>(ex, target, parts, mode, options, control, sink);
  if (n <= 256) return run_search<4>(ex, target, parts, mode, options, control, sink);
  return run_search<8>(ex, target, parts, mode, options, control, sink);
}

}  // namespace somaplan
