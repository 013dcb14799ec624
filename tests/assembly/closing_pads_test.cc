// Every part must stay stable while the final pats close the pads
// (planner/src/assemble/closing_pads.h), whichever parts they close first.
#include <gtest/gtest.h>

#include "assemble/closing_pads.h"

namespace somaplan {
namespace {

using detail::Pads;
using detail::pads_close_stably;

Solution solution(const std::vector<Cells>& parts) {
  Solution s;
  for (const Cells& c : parts) s.parts.push_back({0, 0, 0, c});
  return s;
}

Shape shape_of(const std::vector<Cells>& parts) {
  Shape t;
  for (const Cells& c : parts) t.cells.insert(t.cells.end(), c.begin(), c.end());
  return t;
}

// One cubie on another: moved by its pads half a cubit or more beyond its support (closed at no
// pad), its centre is on the edge of what holds it up, or beyond: it topples.
TEST(ClosingPads, APartLeftOverTheEdgeOfItsClosedSupportTopples) {
  const std::vector<Cells> tower = {{{0, 0, 0}}, {{0, 0, 1}}};
  Pads pads;
  pads.x = {0, 0};
  pads.y = {0, 0};
  // The upper cubie over the lower one, both at no pad: stable however closed.
  EXPECT_TRUE(pads_close_stably(shape_of(tower), solution(tower), pads, 0.125));
  // Four pads (half a cubit) out: its centre on the edge of its support: it topples.
  pads.x = {0, 4};
  int unstable = -1;
  EXPECT_FALSE(pads_close_stably(shape_of(tower), solution(tower), pads, 0.125, &unstable));
  EXPECT_EQ(unstable, 1);
  // Three pads out: five eighths of its square rest on the support, the centre inside.
  pads.x = {0, 3};
  EXPECT_TRUE(pads_close_stably(shape_of(tower), solution(tower), pads, 0.125));
  // Along y just the same.
  pads.x = {0, 0};
  pads.y = {0, 4};
  EXPECT_FALSE(pads_close_stably(shape_of(tower), solution(tower), pads, 0.125));
}

}  // namespace
}  // namespace somaplan
