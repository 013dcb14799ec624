// Parts, part sets and their validation against a target (parts.h).
#include "somaplan/geometry/parts.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "cell_checks.h"
#include "somaplan/core/errors.h"
#include "somaplan/geometry/separation.h"

namespace somaplan {

namespace detail {

std::optional<std::pair<size_t, size_t>> find_duplicate(const Cells& cells) {
  std::map<Cell, size_t> first_seen;
  for (size_t i = 0; i < cells.size(); ++i) {
    auto [it, inserted] = first_seen.emplace(cells[i], i);
    if (!inserted) return std::pair{it->second, i};
  }
  return std::nullopt;
}

}  // namespace detail

PartSet soma_parts() {
  // RULES.md section 1, in the order of its table.
  return {
      {"vee", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
      {"ell", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}},
      {"tee", {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}},
      {"zed", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}}},
      {"fork3", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
      {"left", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}},
      {"right", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}},
  };
}

int volume(const PartSet& parts) {
  int v = 0;
  for (const Part& p : parts) v += static_cast<int>(p.cells.size());
  return v;
}

std::vector<int> mirror_partners(const PartSet& parts) {
  const int n = static_cast<int>(parts.size());
  // Any improper rotation will do: mirroring is the same up to a proper rotation.
  const Rotation& mirror = all_rotations()[kProperRotations];
  std::vector<int> partner(n, -1);
  for (int i = 0; i < n; ++i) {
    if (partner[i] != -1) continue;
    const Cells image = rotate(parts[i].cells, mirror);
    if (congruent(parts[i].cells, image)) {
      partner[i] = i;  // its own mirror image
      continue;
    }
    // A chiral part pairs with the first unpaired copy of its mirror image, so that repeated
    // chiral parts (two lefts, two rights) pair one to one.
    for (int j = i + 1; j < n; ++j) {
      if (partner[j] == -1 && congruent(parts[j].cells, image)) {
        partner[i] = j;
        partner[j] = i;
        break;
      }
    }
  }
  return partner;
}

namespace {

[[noreturn]] void fail(const char* code, const std::string& where, const std::string& message) {
  throw InputError(code, where, message);
}

// The checks every cell list gets, target or part: non-empty, within size, no repeated cell.
void check_cells(const Cells& cells, const std::string& what, int max_cells) {
  if (cells.empty()) fail(what == "target" ? "empty_shape" : "empty_part", what, "has no cells");
  if (static_cast<long long>(cells.size()) > max_cells)
    fail("too_many_cells", what,
         "has " + std::to_string(cells.size()) + " cells; the limit is " +
             std::to_string(max_cells));
  for (Cell c : cells)
    if (std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)}) > kMaxCoordinate)
      fail("out_of_range", what,
           "cell " + to_string(c) + " is out of range: coordinates must lie within +-" +
               std::to_string(kMaxCoordinate));
  if (auto dup = detail::find_duplicate(cells))
    fail("duplicate_cell", what,
         "cell " + to_string(cells[dup->second]) + " is listed twice (cells " +
             std::to_string(dup->first) + " and " + std::to_string(dup->second) + ")");
}

}  // namespace

void validate(const Shape& target, const PartSet& parts, int max_cells) {
  if (parts.empty()) fail("empty_part_set", "parts", "the part set has no parts");
  std::set<std::string> names;
  long long total = 0;
  for (const Part& p : parts) {
    if (p.name.empty()) fail("empty_name", "parts", "a part has an empty name");
    const std::string what = "part '" + p.name + "'";
    if (!names.insert(p.name).second)
      fail("duplicate_part", what, "two parts are named '" + p.name + "'");
    check_cells(p.cells, what, max_cells);
    if (auto apart = separation(p.cells))
      fail("not_connected", what,
           "is not face-connected: cell " + to_string(apart->cell) + " is not joined to " +
               to_string(p.cells[0]));
    total += static_cast<long long>(p.cells.size());
  }
  if (total > max_cells)
    fail("too_many_cells", "parts",
         "the parts have " + std::to_string(total) + " cells; the limit is " +
             std::to_string(max_cells));
  check_cells(target.cells, "target", max_cells);
  // RULES.md 1: the target's lowest layer stands on the table. A lifted target would leave
  // every part of its lowest layer unsupported; say so rather than report "no plan".
  const int lowest = bounding_box(target.cells).min.z;
  if (lowest != 0)
    fail("not_on_table", "target",
         "the lowest layer is at z = " + std::to_string(lowest) +
             "; a target stands on the table, so its lowest layer must be z = 0");
  if (static_cast<long long>(target.cells.size()) != total)
    fail("volume_mismatch", "target",
         "has " + std::to_string(target.cells.size()) + " cells but the parts have " +
             std::to_string(total));
}

}  // namespace somaplan
