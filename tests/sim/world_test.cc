// The simulated work cell's judgements at their limits: a rest or a fall exactly at the limit is
// judged by the geometry, not by which way the round-off of the poses happened to go.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "adept_sim/world/cell_world.h"

namespace somaplan::sim {
namespace {

// Bedlam's M after a pat of zvpaticube (cubit 25.4): the corners of the squares it rests on,
// as the poses gave them (mm; the two x = 62.23 edges differ by round-off), and its centre,
// 0.635 mm inside the right edge. It rests stably there; the hull once came out non-convex.
TEST(SimWorld, ContactCornersEqualToWithinRoundOffMakeOneConvexHull) {
  const std::vector<Eigen::Vector2d> corners = {{53.975000000000037, 180.97499999999999},
                                                {53.975000000000037, 203.19999999999996},
                                                {62.22999999999999, 180.97499999999999},
                                                {62.22999999999999, 203.19999999999996},
                                                {53.975000000000037, 206.375},
                                                {53.975000000000037, 231.77499999999998},
                                                {62.229999999999976, 206.375},
                                                {62.229999999999976, 231.77499999999998},
                                                {28.575000000000049, 206.375},
                                                {28.575000000000049, 212.72499999999994},
                                                {36.829999999999984, 206.375},
                                                {36.829999999999984, 212.72499999999994},
                                                {28.575000000000049, 212.72499999999997},
                                                {28.575000000000049, 231.77499999999998},
                                                {36.829999999999984, 212.72499999999997},
                                                {36.829999999999984, 231.77499999999998}};
  const std::vector<Eigen::Vector2d> h = convex_hull(corners);
  EXPECT_EQ(h.size(), 5u);
  EXPECT_TRUE(strictly_inside(h, Eigen::Vector2d(61.595000000000041, 213.995)));
  // What the hull judges could fail: just outside the right edge, and on it.
  EXPECT_FALSE(strictly_inside(h, Eigen::Vector2d(62.3, 213.995)));
  EXPECT_FALSE(strictly_inside(h, Eigen::Vector2d(62.23, 213.995)));
}

// One cubie gripped on the main table, lifted by `lift` mm and released.
std::string release_after_lift(double lift) {
  const double c = 31.75;
  WorkCell cell = default_work_cell(c, {"b1"});
  HandSettings hand{c, 0.2 * c, 0.1 * c};
  const TaughtLocation b1 = cell.locations.at("b1");
  PartState cubie{"cubie", "b1", {Cell{0, 0, 0}}, {Eigen::Vector3d(0, 0, c / 2)}, {}};
  cubie.pose = Eigen::Translation3d(b1.position);
  CellWorld world(cell, hand, {cubie}, WorldOptions{false, {}, std::nullopt});
  const val2::Site site{"test", 1, "test", {"test"}};
  Eigen::Isometry3d grip = tool_pose(b1);
  grip.translation().z() += c / 2;  // the fingertips half a cubit down the cubie
  Eigen::Isometry3d above = grip;
  above.translation().z() += 4 * c;
  try {
    world.move("MOVES", above, true, site);
    world.move("MOVES", grip, true, site);
    world.hand("CLOSEI", site);
    EXPECT_EQ(world.held(), 0);
    Eigen::Isometry3d up = grip;
    up.translation().z() += lift;
    world.move("MOVES", up, true, site);
    world.hand("OPENI", site);
  } catch (const Fault& f) {
    return f.what();
  }
  return "";
}

// RULES.md's drop allowance plus the cell's fall tolerance bound a release's fall, inclusive:
// Bedlam's tilted gets hold a part the pats' overtravel (0.05 cubit) high, and it falls exactly
// the allowance (4.7625 mm at cubit 31.75), more or less by round-off depending on the cubit.
TEST(SimWorld, AFallOfExactlyTheAllowanceIsNoFaultAndALongerOneIs) {
  const double allowance = 0.1 * 31.75 + 0.05 * 31.75;
  EXPECT_EQ(release_after_lift(allowance), "");
  EXPECT_EQ(release_after_lift(allowance + 1e-9), "");  // round-off of the poses
  const std::string longer = release_after_lift(allowance + 0.01);
  EXPECT_NE(longer.find("released cubie falls 4.77 mm"), std::string::npos) << longer;
}

}  // namespace
}  // namespace somaplan::sim
