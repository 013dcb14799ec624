#include "somaplan/solve/solver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <thread>

#include "somaplan/core/errors.h"
#include "somaplan/geometry/parts.h"

namespace somaplan {
namespace {

Shape box(int x, int y, int z) {
  Shape s{"box", {}};
  for (int k = 0; k < z; ++k)
    for (int j = 0; j < y; ++j)
      for (int i = 0; i < x; ++i) s.cells.push_back({i, j, k});
  s.cells = sorted(s.cells);
  return s;
}

SolverOptions one_thread() {
  SolverOptions o;
  o.threads = 1;
  return o;
}

TEST(Solver, CubeHas11520FixedSolutions) {
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::count, {}, nullptr, {});
  EXPECT_EQ(st.solutions, 11520u);
  // Orbit expansion reports each of the 240 classes' images from one leaf, so the search has
  // at least one node per class (the live search needs fewer nodes than there are solutions).
  EXPECT_GT(st.nodes, 240u);
}

TEST(Solver, CubeHas240DistinctSolutions) {
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, {}, nullptr, {});
  EXPECT_EQ(st.solutions, 240u);
  EXPECT_EQ(st.symmetries, 48);
}

TEST(Solver, EveryOptimisationKeepsTheCount) {
  for (int mask = 0; mask < 8; ++mask) {
    SolverOptions o;
    o.check_walled_off_regions = mask & 1;
    o.fewest_alternatives_first = mask & 2;
    o.sticking_up_first = mask & 4;
    EXPECT_EQ(solve(box(3, 3, 3), soma_parts(), SolveMode::count, o, nullptr, {}).solutions, 11520u)
        << mask;
    EXPECT_EQ(solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, o, nullptr, {}).solutions,
              240u)
        << mask;
  }
}

TEST(Solver, KeepingSymmetricRotationsMultipliesSolutionsByTheirOrders) {
  // Without optimisation 2 each part's equivalent rotations are tried separately, so every
  // solution is found once per combination: 11520 * (2*1*2*2*3*2*2) for the Soma set.
  SolverOptions o;
  o.remove_symmetric_rotations = false;
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::count, o, nullptr, {});
  EXPECT_EQ(st.solutions, 11520u * 2 * 1 * 2 * 2 * 3 * 2 * 2);
}

TEST(Solver, AllSolutionsAreDistinctValidAndClosedUnderSymmetry) {
  const Shape cube = box(3, 3, 3);
  const PartSet parts = soma_parts();
  std::set<std::vector<int>> keys;
  std::mutex m;
  solve(cube, parts, SolveMode::all, {}, nullptr, [&](const Solution& s) {
    std::vector<int> key = solution_key(s, cube, parts);
    std::lock_guard<std::mutex> lock(m);
    keys.insert(key);
    return true;
  });
  EXPECT_EQ(keys.size(), 11520u);
  // Closed under the 48 symmetries (reflections swap left and right).
  const auto syms = problem_symmetries(cube, parts);
  ASSERT_EQ(syms.size(), 48u);
  int checked = 0;
  solve(cube, parts, SolveMode::first, one_thread(), nullptr, [&](const Solution& s) {
    for (const Symmetry& g : syms) {
      EXPECT_TRUE(keys.count(solution_key(apply_symmetry(s, g, parts), cube, parts)));
      ++checked;
    }
    return true;
  });
  EXPECT_EQ(checked, 48);
}

TEST(Solver, SolutionsReportConsistentOrientationsAndRotations) {
  const Shape cube = box(3, 3, 3);
  const PartSet parts = soma_parts();
  int seen = 0;
  solve(cube, parts, SolveMode::all, one_thread(), nullptr, [&](const Solution& s) {
    Cells all;
    for (size_t i = 0; i < s.parts.size(); ++i) {
      const PlacedPart& p = s.parts[i];
      EXPECT_EQ(p.part, static_cast<int>(i));
      EXPECT_EQ(normalize(p.cells), orientations(parts[i].cells)[p.orientation].cells);
      EXPECT_EQ(normalize(rotate(parts[i].cells, all_rotations()[p.rotation])), normalize(p.cells));
      all.insert(all.end(), p.cells.begin(), p.cells.end());
    }
    EXPECT_EQ(sorted(all), cube.cells);
    return ++seen < 200;
  });
  EXPECT_EQ(seen, 200);
}

TEST(Solver, DistinctRepresentativesCoverEveryClassOnce) {
  const Shape cube = box(3, 3, 3);
  const PartSet parts = soma_parts();
  const auto syms = problem_symmetries(cube, parts);
  std::set<std::vector<int>> classes;
  std::mutex m;
  solve(cube, parts, SolveMode::distinct, {}, nullptr, [&](const Solution& s) {
    std::vector<int> least;
    for (const Symmetry& g : syms) {
      std::vector<int> k = solution_key(apply_symmetry(s, g, parts), cube, parts);
      if (least.empty() || k < least) least = k;
    }
    std::lock_guard<std::mutex> lock(m);
    EXPECT_TRUE(classes.insert(least).second) << "a class was reported twice";
    return true;
  });
  EXPECT_EQ(classes.size(), 240u);
}

TEST(Solver, FirstStopsAndCancellationStops) {
  int calls = 0;
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::first, {}, nullptr,
                              [&](const Solution&) { return ++calls, true; });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(st.solutions, 1u);

  SolveControl control;
  control.cancel = true;
  const SolveStats c =
      solve(box(3, 3, 3), soma_parts(), SolveMode::count, one_thread(), &control, {});
  EXPECT_TRUE(c.cancelled);
  EXPECT_LT(c.solutions, 11520u);

  // A sink returning false stops the search too.
  int taken = 0;
  solve(box(3, 3, 3), soma_parts(), SolveMode::all, {}, nullptr,
        [&](const Solution&) { return ++taken < 5; });
  EXPECT_EQ(taken, 5);
}

TEST(Solver, ProgressCountersAdvance) {
  SolveControl control;
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::count, {}, &control, {});
  EXPECT_EQ(control.solutions.load(), st.solutions);
  EXPECT_GT(control.nodes.load(), 0u);
  EXPECT_LE(control.nodes.load(), st.nodes);
}

// ---- Brute-force oracle -----------------------------------------------------------------
// A deliberately naive exact-cover search, sharing nothing with the solver but geometry.h:
// parts in order, every rotation (duplicates removed by comparing cell sets), every
// translation, no pruning. Counts solutions distinct as cell partitions labelled by part.
uint64_t brute_force_count(const Cells& target, const PartSet& parts) {
  std::vector<std::vector<Cells>> options(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    std::set<Cells> seen;
    for (int r = 0; r < kProperRotations; ++r) {
      const Cells shape = normalize(rotate(parts[p].cells, all_rotations()[r]));
      for (Cell t : target) {
        Cells placed = translate(shape, t - shape[0]);
        bool inside = std::all_of(placed.begin(), placed.end(), [&](Cell c) {
          return std::binary_search(target.begin(), target.end(), c);
        });
        if (inside) seen.insert(placed);
      }
    }
    options[p].assign(seen.begin(), seen.end());
  }
  std::set<Cell> used;
  uint64_t count = 0;
  std::function<void(size_t)> go = [&](size_t p) {
    if (p == parts.size()) {
      ++count;
      return;
    }
    for (const Cells& o : options[p]) {
      if (std::any_of(o.begin(), o.end(), [&](Cell c) { return used.count(c); })) continue;
      for (Cell c : o) used.insert(c);
      go(p + 1);
      for (Cell c : o) used.erase(c);
    }
  };
  go(0);
  return count;
}

TEST(Solver, AgreesWithBruteForceOnRandomShapes) {
  const PartSet soma = soma_parts();
  std::mt19937 rng(20261212);
  int solvable = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // A random subset of 2-4 distinct Soma parts and a random connected shape of their volume,
    // grown inside a 3x3x3 box so that small shapes are often solvable.
    PartSet parts;
    std::vector<int> idx = {0, 1, 2, 3, 4, 5, 6};
    std::shuffle(idx.begin(), idx.end(), rng);
    const int k = 2 + static_cast<int>(rng() % 3);
    int vol = 0;
    for (int i = 0; i < k; ++i) {
      parts.push_back(soma[idx[i]]);
      vol += static_cast<int>(soma[idx[i]].cells.size());
    }
    Cells shape = {{1, 1, 0}};
    while (static_cast<int>(shape.size()) < vol) {
      const Cell from = shape[rng() % shape.size()];
      static constexpr Cell d[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
      const Cell c = from + d[rng() % 6];
      if (c.x < 0 || c.y < 0 || c.z < 0 || c.x > 2 || c.y > 2 || c.z > 2) continue;
      if (std::find(shape.begin(), shape.end(), c) == shape.end()) shape.push_back(c);
    }
    shape = sorted(shape);
    const uint64_t expected = brute_force_count(shape, parts);
    solvable += expected > 0;
    for (int threads : {1, 2}) {
      SolverOptions o;
      o.threads = threads;
      EXPECT_EQ(solve({"random", shape}, parts, SolveMode::count, o, nullptr, {}).solutions,
                expected)
          << "trial " << trial << " threads " << threads;
    }
  }
  EXPECT_GT(solvable, 5);  // the trials must exercise solvable shapes, not only empty ones
}

TEST(Solver, RepeatedPartsAreNotToldApart) {
  // Two identical straight trominoes fill a 3x2x1 box in exactly one way (side by side);
  // two L-trominoes (vee) fill a 3x2 box in 2 ways.
  const PartSet bars = {{"a", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}},
                        {"b", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}};
  EXPECT_EQ(solve(box(3, 2, 1), bars, SolveMode::count, {}, nullptr, {}).solutions, 1u);
  const PartSet vees = {{"a", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                        {"b", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}};
  EXPECT_EQ(solve(box(3, 2, 1), vees, SolveMode::count, {}, nullptr, {}).solutions, 2u);
  EXPECT_EQ(solve(box(3, 2, 1), vees, SolveMode::distinct, {}, nullptr, {}).solutions, 1u);
}

// ---- The live search (issue 13) against the source's search ----------------------------

// Every combination of the live search's techniques gives the cube's counts.
TEST(Solver, EveryLiveTechniqueKeepsTheCount) {
  for (int mask = 0; mask < 64; ++mask) {
    SolverOptions o;
    o.fewest_live_options = mask & 1;
    o.branch_on_parts = mask & 2;
    o.simd = mask & 4;
    o.one_word_fast_path = mask & 8;
    o.check_walled_off_regions = mask & 16;
    o.threads = mask & 32 ? 2 : 1;
    o.sealed_pocket_cut = mask % 3 != 0;
    o.fewest_orbit_representatives = mask % 5 != 0;
    o.exact_counts_to_16 = mask % 7 != 0;
    EXPECT_EQ(solve(box(3, 3, 3), soma_parts(), SolveMode::count, o, nullptr, {}).solutions, 11520u)
        << mask;
    EXPECT_EQ(solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, o, nullptr, {}).solutions,
              240u)
        << mask;
    o.expand_orbits = false;
    EXPECT_EQ(solve(box(3, 3, 3), soma_parts(), SolveMode::count, o, nullptr, {}).solutions, 11520u)
        << mask;
  }
}

// The AVX2 narrowing and the scalar loop build the same lists, so the whole search is the same
// work, node for node (where the CPU has no AVX2 both runs are scalar and this holds trivially).
TEST(Solver, SimdAndScalarSearchTheSameTree) {
  for (const char* mode : {"count", "distinct"}) {
    SolverOptions a = one_thread(), b = one_thread();
    a.expand_orbits = b.expand_orbits = false;
    b.simd = false;
    const SolveMode m = std::string(mode) == "count" ? SolveMode::count : SolveMode::distinct;
    const SolveStats sa = solve(box(3, 3, 3), soma_parts(), m, a, nullptr, {});
    const SolveStats sb = solve(box(3, 3, 3), soma_parts(), m, b, nullptr, {});
    EXPECT_FALSE(sb.simd_used);
    EXPECT_EQ(sa.solutions, sb.solutions) << mode;
    EXPECT_EQ(sa.nodes, sb.nodes) << mode;
    EXPECT_EQ(sa.placements_tried, sb.placements_tried) << mode;
    EXPECT_EQ(sa.dead_cells, sb.dead_cells) << mode;
    EXPECT_EQ(sa.dead_parts, sb.dead_parts) << mode;
  }
}

// The bit-column search (subtrees of short live lists on transposed lists) and the lists it
// replaces are the same search, node for node: the same choices, cuts, mems and solutions in
// the same order. The cube (fixed solutions, classes, the first one) and repeated parts (part
// branches with floors), on one thread so that the order is deterministic.
TEST(Solver, BitColumnsSearchTheSameTree) {
  auto same = [](const Shape& shape, const PartSet& parts, SolveMode m, const std::string& what) {
    SolverOptions a = one_thread(), b = one_thread();
    a.expand_orbits = b.expand_orbits = false;
    b.bit_columns = false;
    std::vector<std::vector<int>> ka, kb;
    auto keys = [&](std::vector<std::vector<int>>& out) {
      return [&](const Solution& s) {
        out.push_back(solution_key(s, shape, parts));
        return true;
      };
    };
    const SolveStats sa = solve(shape, parts, m, a, nullptr, keys(ka));
    const SolveStats sb = solve(shape, parts, m, b, nullptr, keys(kb));
    EXPECT_EQ(sb.column_subtrees, 0u) << what;
    EXPECT_EQ(sa.solutions, sb.solutions) << what;
    EXPECT_EQ(sa.nodes, sb.nodes) << what;
    EXPECT_EQ(sa.placements_tried, sb.placements_tried) << what;
    EXPECT_EQ(sa.dead_cells, sb.dead_cells) << what;
    EXPECT_EQ(sa.dead_parts, sb.dead_parts) << what;
    EXPECT_EQ(sa.sealed_pockets, sb.sealed_pockets) << what;
    EXPECT_EQ(sa.part_branches, sb.part_branches) << what;
    EXPECT_EQ(ka, kb) << what;
    return sa;
  };
  const SolveStats all = same(box(3, 3, 3), soma_parts(), SolveMode::all, "cube all");
  if (all.simd_used) {
    EXPECT_GT(all.column_subtrees, 0u);  // where the CPU has AVX2
  }
  same(box(3, 3, 3), soma_parts(), SolveMode::distinct, "cube distinct");
  same(box(3, 3, 3), soma_parts(), SolveMode::first, "cube first");
  const PartSet soma = soma_parts();
  const PartSet repeated = {soma[0], soma[0], soma[1], soma[1], soma[2], soma[2]};
  int branched = 0;
  for (const Shape& shape : {box(3, 2, 1), box(5, 2, 1), box(7, 2, 1), box(3, 3, 2)}) {
    PartSet parts;
    int vol = 0;
    for (const Part& p : repeated) {
      if (vol + static_cast<int>(p.cells.size()) > static_cast<int>(shape.cells.size())) break;
      parts.push_back(p);
      parts.back().name += std::to_string(parts.size());
      vol += static_cast<int>(p.cells.size());
    }
    if (vol != static_cast<int>(shape.cells.size())) continue;
    branched +=
        same(shape, parts, SolveMode::all, "repeated " + std::to_string(vol)).part_branches > 0;
  }
  // The cube from two 3x3 plates (9 placements each, so that their kind is branched on with a
  // copy left: the floor keeps each pair of plates from being found twice), a vee, an ell and
  // a domino.
  const Part plate{"plate",
                   {{0, 0, 0},
                    {1, 0, 0},
                    {2, 0, 0},
                    {0, 1, 0},
                    {1, 1, 0},
                    {2, 1, 0},
                    {0, 2, 0},
                    {1, 2, 0},
                    {2, 2, 0}}};
  const Part domino{"domino", {{0, 0, 0}, {1, 0, 0}}};
  const PartSet plates = {plate, plate, soma[0], soma[1], domino};
  branched += same(box(3, 3, 3), plates, SolveMode::all, "plates").part_branches > 0;
  EXPECT_GT(branched, 0);  // part branches (and their floors) were exercised
}

// Exact work on the cube's 240 classes (the tree is fixed: the same on 1 and 2 threads). The
// symmetric part with the fewest placements per orbit is restricted (fewer root subtrees) and
// counts compare exactly to 15: 2421 nodes, against 3339 with the rules before (the old
// symmetric part, counts to 7).
TEST(Solver, CubeDistinctNodeCounts) {
  for (int threads : {1, 2}) {
    SolverOptions o;
    o.threads = threads;
    const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, o, nullptr, {});
    EXPECT_EQ(st.solutions, 240u);
    EXPECT_EQ(st.nodes, 2421u) << threads;
    EXPECT_EQ(st.symmetry_placements_removed, 70u);
    o.fewest_orbit_representatives = false;
    o.exact_counts_to_16 = false;
    const SolveStats old = solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, o, nullptr, {});
    EXPECT_EQ(old.solutions, 240u);
    EXPECT_EQ(old.nodes, 3339u) << threads;
  }
}

// Split tasks start from the live list the split left them (a copy), not from a pass over every
// placement: the split into hundreds of tasks costs the small cube tree few extra mems.
TEST(Solver, SplitTasksStartFromTheirSnapshot) {
  SolverOptions one = one_thread(), two;
  two.threads = 2;
  one.expand_orbits = two.expand_orbits = false;  // the direct count: too large to stay unsplit
  const SolveStats a = solve(box(3, 3, 3), soma_parts(), SolveMode::count, one, nullptr, {});
  const SolveStats b = solve(box(3, 3, 3), soma_parts(), SolveMode::count, two, nullptr, {});
  EXPECT_GT(b.tasks, 100u);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_LE(b.placements_tried, a.placements_tried + a.placements_tried / 4);
}

// A small tree is searched unsplit on one thread even when two are asked for (the cube's 240
// classes: 2421 nodes, within the small-tree budget); the same tree, node for node.
TEST(Solver, SmallTreeIsNotSplit) {
  SolverOptions o;
  o.threads = 2;
  SolveControl control;
  const SolveStats st = solve(box(3, 3, 3), soma_parts(), SolveMode::distinct, o, &control, {});
  EXPECT_EQ(st.solutions, 240u);
  EXPECT_EQ(st.nodes, 2421u);
  EXPECT_LT(st.tasks, 20u);
  EXPECT_EQ(control.nodes.load(), st.nodes);
  EXPECT_EQ(control.solutions.load(), 240u);
}

// The live search cuts dead children before they exist: far fewer nodes than the source's
// search, and it branches on parts somewhere.
TEST(Solver, LiveSearchCutsBeforeTheNode) {
  SolverOptions live = one_thread(), old = source_search_options();
  live.expand_orbits = old.expand_orbits = false;
  old.threads = 1;
  const SolveStats a = solve(box(3, 3, 3), soma_parts(), SolveMode::count, live, nullptr, {});
  const SolveStats b = solve(box(3, 3, 3), soma_parts(), SolveMode::count, old, nullptr, {});
  EXPECT_EQ(a.solutions, b.solutions);
  EXPECT_LT(a.nodes * 2, b.nodes);
  EXPECT_GT(a.dead_cells + a.dead_parts, 0u);
  EXPECT_EQ(b.dead_cells + b.dead_parts, 0u);  // the source's search has no such cut
}

// With the static order, the live search reports the solutions in the source's order: the
// assembly planner's plan ranking breaks ties by that order, so plans stay what they were.
TEST(Solver, StaticOrderKeepsTheSourcesSolutionOrder) {
  const Shape cube = box(3, 3, 3);
  const PartSet parts = soma_parts();
  auto sequence = [&](SolverOptions o) {
    o.threads = 1;
    o.expand_orbits = false;
    std::vector<std::vector<int>> keys;
    solve(cube, parts, SolveMode::all, o, nullptr, [&](const Solution& s) {
      keys.push_back(solution_key(s, cube, parts));
      return true;
    });
    return keys;
  };
  SolverOptions live;
  live.fewest_live_options = false;
  const auto a = sequence(live);
  const auto b = sequence(source_search_options());
  ASSERT_EQ(a.size(), 11520u);
  EXPECT_TRUE(a == b);
}

// Repeated parts exercise branching on a part with copies (placed in increasing order so each
// set of placements is found once): the oracle labels copies apart, so it counts each solution
// once per permutation of identical copies.
TEST(Solver, RepeatedPartsAgreeWithBruteForce) {
  const PartSet soma = soma_parts();
  std::mt19937 rng(20261215);
  int solvable = 0;
  for (int trial = 0; trial < 30; ++trial) {
    PartSet parts;
    std::map<int, int> copies;
    const int k = 3 + static_cast<int>(rng() % 2);
    int vol = 0;
    for (int i = 0; i < k; ++i) {
      const int p = static_cast<int>(rng() % 3);  // vee, ell, tee: repeats are likely
      parts.push_back(soma[p]);
      parts.back().name += std::to_string(i);
      ++copies[p];
      vol += static_cast<int>(soma[p].cells.size());
    }
    Cells shape = {{1, 1, 0}};
    while (static_cast<int>(shape.size()) < vol) {
      const Cell from = shape[rng() % shape.size()];
      static constexpr Cell d[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
      const Cell c = from + d[rng() % 6];
      if (c.x < 0 || c.y < 0 || c.z < 0 || c.x > 3 || c.y > 3 || c.z > 1) continue;
      if (std::find(shape.begin(), shape.end(), c) == shape.end()) shape.push_back(c);
    }
    shape = sorted(shape);
    uint64_t perms = 1;
    for (auto [p, n] : copies)
      for (int i = 2; i <= n; ++i) perms *= i;
    const uint64_t labelled = brute_force_count(shape, parts);
    ASSERT_EQ(labelled % perms, 0u);
    solvable += labelled > 0;
    for (int mask = 0; mask < 4; ++mask) {
      SolverOptions o = one_thread();
      o.fewest_live_options = mask & 1;
      o.threads = mask & 2 ? 2 : 1;
      EXPECT_EQ(solve({"random", shape}, parts, SolveMode::count, o, nullptr, {}).solutions,
                labelled / perms)
          << "trial " << trial << " mask " << mask;
    }
    EXPECT_EQ(
        solve({"random", shape}, parts, SolveMode::count, source_search_options(), nullptr, {})
            .solutions,
        labelled / perms)
        << "trial " << trial << " source";
  }
  EXPECT_GT(solvable, 5);
}

// A sink allowed to run concurrently sees every solution once, from more than one thread's
// share of the work; the progress counters end at the split's total.
TEST(Solver, ConcurrentSinkAndTaskProgress) {
  SolverOptions o;
  o.threads = 2;
  o.concurrent_sink = true;
  std::atomic<uint64_t> seen{0};
  SolveControl control;
  const SolveStats st =
      solve(box(3, 3, 3), soma_parts(), SolveMode::all, o, &control, [&](const Solution&) {
        seen.fetch_add(1);
        return true;
      });
  EXPECT_EQ(seen.load(), 11520u);
  EXPECT_GT(st.tasks, 1u);
  EXPECT_EQ(control.tasks_total.load(), st.tasks);
  EXPECT_EQ(control.tasks_done.load(), st.tasks);
}

// The helper thread starts once the calling thread has searched for half a millisecond, so a
// tree of about a tenth of a second (the cube's direct count) runs on both threads.
TEST(Solver, HelperThreadJoinsALargerTree) {
  SolverOptions o;
  o.threads = 2;
  o.expand_orbits = false;
  o.concurrent_sink = true;
  std::mutex m;
  std::set<std::thread::id> threads;
  const SolveStats st =
      solve(box(3, 3, 3), soma_parts(), SolveMode::all, o, nullptr, [&](const Solution&) {
        std::lock_guard<std::mutex> lock(m);
        threads.insert(std::this_thread::get_id());
        return true;
      });
  EXPECT_EQ(st.solutions, 11520u);
  EXPECT_EQ(threads.size(), 2u);
}

TEST(Solver, BadInputIsAnInputError) {
  EXPECT_THROW(solve(box(2, 2, 2), soma_parts(), SolveMode::count, {}, nullptr, {}), InputError);
  EXPECT_THROW(solve({"empty", {}}, soma_parts(), SolveMode::count, {}, nullptr, {}), InputError);
}

}  // namespace
}  // namespace somaplan
