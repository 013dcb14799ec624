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

// A bar of three cubies over a layer of fifteen cubies, each its own part: the bar's bottom
// squares could rest on any of them. With a pad along x on every one, the combinations of
// closed and open parts (2^16 along x) are beyond what the check enumerates: it refuses the
// solution, saying so, rather than accepting it unchecked.
TEST(ClosingPads, TooManyPaddedPartsUnderAPartAreRefusedNotAccepted) {
  std::vector<Cells> parts;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 3; ++y) parts.push_back({{x, y, 0}});
  parts.push_back({{1, 1, 1}, {2, 1, 1}, {3, 1, 1}});
  const int bar = static_cast<int>(parts.size()) - 1;
  Pads pads;
  pads.x.assign(parts.size(), 1);
  pads.y.assign(parts.size(), 0);
  int unstable = -1;
  bool too_many = false;
  EXPECT_FALSE(
      pads_close_stably(shape_of(parts), solution(parts), pads, 0.125, &unstable, &too_many));
  EXPECT_TRUE(too_many);
  EXPECT_EQ(unstable, bar);
  // No pads at all: closing moves nothing, there is one combination, checked: stable.
  pads.x.assign(parts.size(), 0);
  unstable = -1;
  too_many = true;
  EXPECT_TRUE(
      pads_close_stably(shape_of(parts), solution(parts), pads, 0.125, &unstable, &too_many));
  EXPECT_FALSE(too_many);
  EXPECT_EQ(unstable, -1);
}

}  // namespace
}  // namespace somaplan
