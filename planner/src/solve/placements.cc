#include "placements.h"

#include <algorithm>
#include <numeric>

namespace somaplan::detail {

namespace {

int index_of(const Cells& sorted_cells, Cell c) {
  auto it = std::lower_bound(sorted_cells.begin(), sorted_cells.end(), c);
  if (it == sorted_cells.end() || *it != c) return -1;
  return static_cast<int>(it - sorted_cells.begin());
}

bool single_top_cubie(const Cells& cells) {
  const int top = bounding_box(cells).max.z;
  return std::count_if(cells.begin(), cells.end(), [&](Cell c) { return c.z == top; }) == 1;
}

}  // namespace

// The least of a part's normalized images under the proper rotations: two parts are congruent
// exactly when their canonical forms are equal, so grouping costs 24 rotations per part rather
// than 24 per pair.
Cells canonical_form(const Cells& cells) {
  Cells best;
  for (int r = 0; r < kProperRotations; ++r) {
    Cells c = normalize(rotate(cells, all_rotations()[r]));
    if (r == 0 || c < best) best = std::move(c);
  }
  return best;
}

std::vector<Kind> part_kinds(const PartSet& parts) {
  std::vector<Kind> kinds;
  std::vector<Cells> forms;  // canonical form per kind
  for (size_t p = 0; p < parts.size(); ++p) {
    Cells form = canonical_form(parts[p].cells);
    auto same = std::find(forms.begin(), forms.end(), form);
    if (same != forms.end()) {
      kinds[same - forms.begin()].members.push_back(static_cast<int>(p));
    } else {
      forms.push_back(std::move(form));
      kinds.push_back({{static_cast<int>(p)}, static_cast<int>(parts[p].cells.size()), -1});
    }
  }
  const Rotation& reflect = all_rotations()[kProperRotations];
  for (size_t k = 0; k < kinds.size(); ++k) {
    const Cells mirrored = canonical_form(rotate(forms[k], reflect));
    auto it = std::find(forms.begin(), forms.end(), mirrored);
    // A mirror kind must have as many parts, or reflections are not symmetries of the set.
    if (it != forms.end() && kinds[it - forms.begin()].members.size() == kinds[k].members.size()) {
      kinds[k].mirror = static_cast<int>(it - forms.begin());
    }
  }
  return kinds;
}

Expansion expand(const Shape& target, const PartSet& parts, const SolverOptions& options,
                 bool with_orientation_maps) {
  Expansion ex;
  const Cells cells = sorted(target.cells);
  ex.n = static_cast<int>(cells.size());
  ex.kinds = part_kinds(parts);

  // Orientations per kind (optimisation 2 drops equivalent rotations but they stay recorded
  // in Orientation::rotations for the regrasp planner).
  // Each member's own orientation list, computed once: members of a kind may be given in
  // different rotations, so their orientation indices differ.
  std::vector<std::vector<Orientation>> own(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) own[p] = orientations(parts[p].cells);
  for (const Kind& kind : ex.kinds) {
    std::vector<KindOrientation> kos;
    const std::vector<Orientation>& base = own[kind.members[0]];
    auto add = [&](const Cells& c, int rotation) {
      KindOrientation ko;
      ko.cells = c;
      ko.rotation = rotation;
      ko.sticking_up = single_top_cubie(c);
      for (int m : kind.members) {
        for (size_t o = 0; o < own[m].size(); ++o) {
          if (own[m][o].cells == c) {
            ko.member_orientation.push_back(static_cast<int>(o));
            ko.member_rotation.push_back(own[m][o].rotations[0]);
          }
        }
      }
      kos.push_back(std::move(ko));
    };
    for (const Orientation& o : base) {
      if (options.remove_symmetric_rotations) {
        add(o.cells, o.rotations[0]);
        ex.rotations_removed += o.rotations.size() - 1;
      } else {
        for (int r : o.rotations) add(o.cells, r);
      }
    }
    // Optimisation 5: orientations with a single cubie sticking up first (stable).
    if (options.sticking_up_first) {
      std::stable_partition(kos.begin(), kos.end(),
                            [](const KindOrientation& k) { return k.sticking_up; });
      for (const KindOrientation& k : kos) ex.sticking_up_orientations += k.sticking_up;
    }
    ex.orientations.push_back(std::move(kos));
  }

  // Optimisation 1: every translation of every orientation that lies inside the target.
  std::vector<PlacementInfo> all;
  for (size_t k = 0; k < ex.kinds.size(); ++k) {
    for (size_t o = 0; o < ex.orientations[k].size(); ++o) {
      const KindOrientation& ko = ex.orientations[k][o];
      if (options.allow_orientation) {
        bool allowed = false;
        for (size_t m = 0; m < ex.kinds[k].members.size(); ++m) {
          allowed |= options.allow_orientation(ex.kinds[k].members[m], ko.member_orientation[m]);
        }
        if (!allowed) continue;
      }
      std::vector<int> bits;
      bits.reserve(ko.cells.size());
      for (Cell t : cells) {
        const Cell offset = t - ko.cells[0];
        bits.clear();
        for (Cell c : ko.cells) {
          const int i = index_of(cells, c + offset);
          if (i < 0) break;
          bits.push_back(i);
        }
        if (bits.size() == ko.cells.size()) {
          all.push_back({static_cast<int>(k), static_cast<int>(o), bits, 0});
        }
      }
    }
  }

  // Optimisation 4 (fewest alternatives first): number the cubicles so that the ones covered
  // by the fewest placements come first; the search always fills the lowest empty number.
  std::vector<int> order(ex.n);
  std::iota(order.begin(), order.end(), 0);
  if (options.fewest_alternatives_first) {
    // Greedy and compact: the next cubicle is, among those touching the ones already numbered
    // (any, at the start), the one covered by the fewest placements; ties keep (z, y, x) order.
    // A plain sort by cover count scatters the order over the target and makes the frontier
    // ragged, which costs more than it saves (bench/solver_bench.cc measures both).
    std::vector<int> cover(ex.n, 0);
    for (const PlacementInfo& p : all) {
      for (int b : p.bits) ++cover[b];
    }
    std::vector<bool> numbered(ex.n, false), touching(ex.n, false);
    for (int b = 0; b < ex.n; ++b) {
      int best = -1;
      for (int c = 0; c < ex.n; ++c) {
        if (numbered[c]) continue;
        const bool eligible = b == 0 || touching[c];
        const bool best_eligible = best >= 0 && (b == 0 || touching[best]);
        if (best < 0 || (eligible && !best_eligible) ||
            (eligible == best_eligible && cover[c] < cover[best])) {
          best = c;
        }
      }
      order[b] = best;
      numbered[best] = true;
      for (int d = 0; d < 6; ++d) {
        static constexpr Cell kFaces[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                           {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
        int i = index_of(cells, cells[best] + kFaces[d]);
        if (i >= 0) touching[i] = true;
      }
    }
  }
  std::vector<int> bit_of(ex.n);
  for (int b = 0; b < ex.n; ++b) bit_of[order[b]] = b;
  ex.cell_of_bit.resize(ex.n);
  for (int i = 0; i < ex.n; ++i) ex.cell_of_bit[bit_of[i]] = cells[i];
  for (PlacementInfo& p : all) {
    for (int& b : p.bits) b = bit_of[b];
    std::sort(p.bits.begin(), p.bits.end());
    p.anchor = p.bits[0];
  }
  // Group by anchor, then kind; within a kind the orientation order (sticking-up first).
  std::stable_sort(all.begin(), all.end(), [](const PlacementInfo& a, const PlacementInfo& b) {
    if (a.anchor != b.anchor) return a.anchor < b.anchor;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.orientation < b.orientation;
  });
  ex.placements = std::move(all);

  ex.neighbours.resize(ex.n);
  static constexpr Cell kFaces[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int b = 0; b < ex.n; ++b) {
    for (Cell d : kFaces) {
      int i = index_of(cells, ex.cell_of_bit[b] + d);
      if (i >= 0) ex.neighbours[b].push_back(bit_of[i]);
    }
  }

  for (const Symmetry& s : target_symmetries(target, ex.kinds)) {
    BitSymmetry bs;
    bs.symmetry = s;
    const Rotation& r = all_rotations()[s.rotation];
    for (int b = 0; b < ex.n; ++b) {
      bs.perm.push_back(bit_of[index_of(cells, r.apply(ex.cell_of_bit[b]) + s.offset)]);
    }
    for (size_t k = 0; k < ex.kinds.size(); ++k) {
      const int to = r.proper() ? static_cast<int>(k) : ex.kinds[k].mirror;
      bs.kind_map.push_back(to);
      if (!with_orientation_maps) continue;
      std::vector<int> map;
      for (const KindOrientation& ko : ex.orientations[k]) {
        const Cells image = normalize(rotate(ko.cells, r));
        int found = -1;
        for (size_t o = 0; o < ex.orientations[to].size() && found < 0; ++o) {
          if (ex.orientations[to][o].cells == image) found = static_cast<int>(o);
        }
        map.push_back(found);  // always found: a kind's orientations are all its rotations
      }
      bs.orientation_map.push_back(std::move(map));
    }
    ex.symmetries.push_back(std::move(bs));
  }
  return ex;
}

}  // namespace somaplan::detail
