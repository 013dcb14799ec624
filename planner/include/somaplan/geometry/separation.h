// Where a cell list falls apart: for the error messages that refuse a part or a target that is
// not face-connected (parts.cc, io.cc, the daemon's job requests), so each names the same cell
// for the same input.
#pragma once

#include <cstddef>
#include <optional>

#include "somaplan/geometry/geometry.h"

namespace somaplan {

struct Separation {
  Cell cell;     // the first cell, in input order, not joined to cells[0] through shared faces
  size_t apart;  // how many distinct cells are not joined to cells[0]
};

// nullopt when cells is empty or face-connected (geometry.h face_connected); otherwise where it
// falls apart. Only the refusal path pays for the flood fill.
std::optional<Separation> separation(const Cells& cells);

}  // namespace somaplan
