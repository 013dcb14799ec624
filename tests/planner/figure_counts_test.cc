// Every shipped figure with a published count, solved: the solver's numbers must equal the
// sources'. A disagreement means a wrong transcription of the shape, a wrong reading of what
// the source counts, or a solver bug; each is worth knowing.
//
// Classes are counted from first principles here, not by the solver's symmetry breaking: every
// fixed-position solution is enumerated and mapped to its least image under the group, and the
// distinct least images are counted. The group is the target's self-maps (problem_symmetries),
// restricted to proper rotations for CountKind::rotation. The solver's own distinct mode is then
// checked against the same number, which cross-checks its symmetry breaking on ~50 shapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "somaplan/geometry/geometry.h"
#include "somaplan/input/library.h"
#include "somaplan/solve/solver.h"

namespace somaplan {
namespace {

struct Counts {
  uint64_t fixed = 0, rotation = 0, rotation_reflection = 0, solver_distinct = 0;
  int rotations = 0, symmetries = 0;
  bool mirror_closed = false;
  double seconds = 0;
};

Counts count(const Figure& f, const PartSet& parts) {
  const auto start = std::chrono::steady_clock::now();
  Counts out;
  const Cells cells = sorted(f.shape.cells);
  const std::vector<Symmetry> group = problem_symmetries(f.shape, parts);
  std::map<Cell, int> index;
  for (size_t i = 0; i < cells.size(); ++i) index[cells[i]] = static_cast<int>(i);

  // Parts of one shape are interchangeable: a cell is labelled by its part's kind (the lowest
  // index of an identical part) and the copy's rank by first appearance in cell order, so the
  // partition between copies is kept but not which copy is which.
  const int n = static_cast<int>(parts.size());
  std::vector<int> kind(n);
  for (int i = 0; i < n; ++i) {
    kind[i] = i;
    for (int j = 0; j < i; ++j)
      if (congruent(parts[j].cells, parts[i].cells)) {
        kind[i] = kind[j];
        break;
      }
  }
  const std::vector<int> partner = mirror_partners(parts);
  out.mirror_closed = std::find(partner.begin(), partner.end(), -1) == partner.end();
  auto label = [&](const std::vector<int>& owner) {
    std::vector<int> key(owner.size()), rank(n, -1), seen(n, 0);
    for (size_t i = 0; i < owner.size(); ++i) {
      const int p = owner[i];
      if (rank[p] < 0) rank[p] = seen[kind[p]]++;
      key[i] = kind[p] * 1024 + rank[p];
    }
    return key;
  };

  // Each symmetry as a permutation of the target's sorted cells.
  struct Perm {
    bool proper;
    std::vector<int> to;
  };
  std::vector<Perm> perms;
  for (const Symmetry& s : group) {
    Perm p{all_rotations()[s.rotation].proper(), {}};
    for (Cell c : cells) p.to.push_back(index.at(all_rotations()[s.rotation].apply(c) + s.offset));
    out.rotations += p.proper;
    perms.push_back(std::move(p));
  }
  out.symmetries = static_cast<int>(group.size());

  std::set<std::vector<int>> by_rotation, by_both;
  SolverOptions one;
  one.threads = 1;
  solve(f.shape, parts, SolveMode::all, one, nullptr, [&](const Solution& s) {
    ++out.fixed;
    std::vector<int> owner(cells.size(), -1), image(cells.size());
    for (const PlacedPart& p : s.parts)
      for (Cell c : p.cells) owner[index.at(c)] = p.part;
    const std::vector<int> key = label(owner);
    std::vector<int> least_rot = key, least_all = key;
    for (const Perm& p : perms) {
      // A reflection turns each part into its mirror partner.
      for (size_t i = 0; i < owner.size(); ++i)
        image[p.to[i]] = p.proper ? owner[i] : partner[owner[i]];
      const std::vector<int> k = label(image);
      if (p.proper) least_rot = std::min(least_rot, k);
      if (out.mirror_closed) least_all = std::min(least_all, k);
    }
    by_rotation.insert(least_rot);
    by_both.insert(least_all);
    return true;
  });
  out.rotation = by_rotation.size();
  out.rotation_reflection = by_both.size();
  out.solver_distinct = solve(f.shape, parts, SolveMode::distinct, {}, nullptr, {}).solutions;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

uint64_t of_kind(const Counts& c, CountKind k) {
  switch (k) {
    case CountKind::fixed:
      return c.fixed;
    case CountKind::rotation:
      return c.rotation;
    case CountKind::rotation_reflection:
      return c.rotation_reflection;
  }
  return 0;
}

// Figures whose full enumeration of fixed solutions is too long for the unit suite (Bedlam:
// ~460000); BedlamDistinctSolutions below checks Bedlam's published count by the solver's
// symmetry breaking instead (with SOMAPLAN_SLOW_TESTS=1, as CI sets it).
bool slow(const Figure& f) {
  return f.puzzle == "bedlam";
}

TEST(FigureCounts, EveryPublishedCountMatchesTheSolver) {
  int checked = 0;
  for (const Figure& f : figures()) {
    if (f.counts.empty() || slow(f)) continue;
    SCOPED_TRACE(f.name);
    const Counts c = count(f, find_puzzle(f.puzzle)->parts);
    std::printf("%-20s fixed %6llu  rotation %6llu  rot+refl %6llu  |G| %2d (%2d proper)  %.2fs\n",
                f.name.c_str(), static_cast<unsigned long long>(c.fixed),
                static_cast<unsigned long long>(c.rotation),
                static_cast<unsigned long long>(c.rotation_reflection), c.symmetries, c.rotations,
                c.seconds);
    for (const PublishedCount& p : f.counts) {
      if (p.kind == CountKind::rotation_reflection) {
        ASSERT_TRUE(c.mirror_closed);
      }
      EXPECT_EQ(of_kind(c, p.kind), p.value) << to_string(p.kind) << " from " << p.source;
    }
    // The solver's symmetry breaking agrees with counting classes by least images.
    EXPECT_EQ(c.solver_distinct, c.mirror_closed ? c.rotation_reflection : c.rotation);
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

}  // namespace
}  // namespace somaplan

namespace somaplan {
namespace {

// Bedlam by the solver's symmetry breaking alone (SOMAPLAN_SLOW_TESTS=1): no reflection is a
// symmetry (its chiral parts have no mirror partners), so distinct = classes under rotation.
TEST(FigureCounts, BedlamDistinctSolutions) {
  if (std::getenv("SOMAPLAN_SLOW_TESTS") == nullptr) GTEST_SKIP() << "set SOMAPLAN_SLOW_TESTS=1";
  const Figure* f = find_figure("bedlam");
  const PartSet& parts = find_puzzle("bedlam")->parts;
  EXPECT_EQ(problem_symmetries(f->shape, parts).size(), 24u);
  const SolveStats st = solve(f->shape, parts, SolveMode::distinct, {}, nullptr, {});
  std::printf("bedlam: %llu distinct in %.1fs, %llu nodes\n",
              static_cast<unsigned long long>(st.solutions), st.seconds,
              static_cast<unsigned long long>(st.nodes));
  EXPECT_EQ(st.solutions, f->published_count);
  // The tree is fixed (the same on any number of threads): its size is the solver's figure.
  EXPECT_EQ(st.nodes, 13213031u);
}

}  // namespace
}  // namespace somaplan
