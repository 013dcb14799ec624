// Spacing pads (RULES.md 7): per horizontal axis, each part's offset in pads.
//
// Along +x: a part with no other part touching its -x faces has offset 0; otherwise 1 + the
// largest offset of the parts touching its -x faces (the same for y). This is the longest path
// in the "touches my -x faces" relation; a cycle in it (parts interlocked along the axis) means
// the solution cannot be spaced and is not assemblable.
#pragma once

#include <cstdint>
#include <vector>

#include "somaplan/geometry/geometry.h"

namespace somaplan::detail {

struct Pads {
  bool cycle = false;     // along x or y
  std::vector<int> x, y;  // per part (unset when cycle)
};

// parts[i] are the final cells of part i; they must not overlap.
Pads pad_offsets(const std::vector<Cells>& parts);

// The same from the touching relation as bit masks (at most 64 parts): below_x[p] holds the
// parts touching p's -x faces, below_y[p] those touching its -y faces.
Pads pad_offsets(const std::vector<uint64_t>& below_x, const std::vector<uint64_t>& below_y);

}  // namespace somaplan::detail
