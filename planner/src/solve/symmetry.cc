// Symmetries of the target and of solutions (solver.h).
#include <algorithm>
#include <cassert>
#include <map>

#include "placements.h"
#include "somaplan/solve/solver.h"

namespace somaplan {

namespace {

std::vector<Symmetry> self_maps(const Shape& target, bool with_improper, bool vertical_only) {
  std::vector<Symmetry> out;
  const Cells cells = sorted(target.cells);
  if (cells.empty()) return out;
  const Cells norm = normalize(cells);
  const Cell min = bounding_box(cells).min;
  const auto& rots = all_rotations();
  for (int r = 0; r < (with_improper ? kAllRotations : kProperRotations); ++r) {
    // A turn about the vertical keeps z: its matrix maps (0,0,1) to (0,0,1).
    if (vertical_only && rots[r].apply({0, 0, 1}) != Cell{0, 0, 1}) continue;
    const Cells turned = rotate(cells, rots[r]);
    if (normalize(turned) != norm) continue;
    out.push_back({r, min - bounding_box(turned).min});
  }
  return out;
}

// For each part, a part of the kind it maps to under a symmetry, keeping copies apart.
std::vector<int> part_map(const std::vector<detail::Kind>& kinds, int n_parts, bool improper) {
  std::vector<int> map(n_parts, -1);
  for (const detail::Kind& k : kinds) {
    const detail::Kind& to = improper ? kinds[k.mirror] : k;
    for (size_t i = 0; i < k.members.size(); ++i) map[k.members[i]] = to.members[i];
  }
  return map;
}

}  // namespace

namespace detail {

std::vector<Symmetry> target_symmetries(const Shape& target, const std::vector<Kind>& kinds) {
  const bool mirror_closed =
      std::all_of(kinds.begin(), kinds.end(), [](const detail::Kind& k) { return k.mirror >= 0; });
  return self_maps(target, mirror_closed, false);
}

}  // namespace detail

std::vector<Symmetry> problem_symmetries(const Shape& target, const PartSet& parts) {
  return detail::target_symmetries(target, detail::part_kinds(parts));
}

std::vector<Symmetry> vertical_symmetries(const Shape& target) {
  return self_maps(target, false, true);
}

Solution apply_symmetry(const Solution& s, const Symmetry& sym, const PartSet& parts) {
  const Rotation& r = all_rotations()[sym.rotation];
  const std::vector<detail::Kind> kinds = detail::part_kinds(parts);
  const std::vector<int> to = part_map(kinds, static_cast<int>(parts.size()), !r.proper());
  Solution out;
  out.parts.resize(s.parts.size());
  for (const PlacedPart& p : s.parts) {
    PlacedPart q;
    q.part = to[p.part];
    for (Cell c : p.cells) q.cells.push_back(r.apply(c) + sym.offset);
    q.cells = sorted(q.cells);
    const Cells shape = normalize(q.cells);
    const std::vector<Orientation> os = orientations(parts[q.part].cells);
    for (size_t o = 0; o < os.size(); ++o) {
      if (os[o].cells == shape) {
        q.orientation = static_cast<int>(o);
        q.rotation = os[o].rotations[0];
      }
    }
    out.parts[q.part] = std::move(q);
  }
  return out;
}

std::vector<int> solution_key(const Solution& s, const Shape& target, const PartSet& parts) {
  const Cells cells = sorted(target.cells);
  const std::vector<detail::Kind> kinds = detail::part_kinds(parts);
  std::vector<int> kind_of(parts.size());
  for (size_t k = 0; k < kinds.size(); ++k) {
    for (int m : kinds[k].members) kind_of[m] = static_cast<int>(k);
  }
  std::vector<int> owner(cells.size(), -1);
  for (const PlacedPart& p : s.parts) {
    for (Cell c : p.cells) {
      auto it = std::lower_bound(cells.begin(), cells.end(), c);
      assert(it != cells.end() && *it == c);
      owner[it - cells.begin()] = p.part;
    }
  }
  // Label = kind's first member, then the copy's rank by first appearance, so copies of one
  // shape are interchangeable but the partition between them is kept.
  std::vector<int> key(cells.size());
  std::map<int, int> rank;  // part -> rank among its kind by first appearance
  std::vector<int> seen_of_kind(kinds.size(), 0);
  for (size_t i = 0; i < cells.size(); ++i) {
    const int p = owner[i];
    const int k = kind_of[p];
    auto [it, fresh] = rank.try_emplace(p, seen_of_kind[k]);
    if (fresh) ++seen_of_kind[k];
    key[i] = kinds[k].members[0] * 1024 + it->second;
  }
  return key;
}

}  // namespace somaplan
