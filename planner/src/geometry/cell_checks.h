// Checks on raw cell lists shared by validate() (parts.cc) and the parsers (io.cc), so that a
// JSON part and a validated part are refused for the same reasons with the same words. (Where a
// list falls apart is public: somaplan/geometry/separation.h.)
#pragma once

#include <cstddef>
#include <optional>
#include <utility>

#include "somaplan/geometry/geometry.h"

namespace somaplan::detail {

// Indices (first, second) of the earliest repeated cell in input order: cells[second] equals
// cells[first], first < second. nullopt when all cells are distinct.
std::optional<std::pair<size_t, size_t>> find_duplicate(const Cells& cells);

}  // namespace somaplan::detail
