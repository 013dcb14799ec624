#include "somaplan/geometry/geometry.h"

#include <gtest/gtest.h>

#include <set>

namespace somaplan {
namespace {

TEST(Rotations, FortyEightDistinctProperFirstIdentityFirst) {
  const auto& rots = all_rotations();
  std::set<std::array<std::array<int8_t, 3>, 3>> seen;
  for (int i = 0; i < kAllRotations; ++i) {
    seen.insert(rots[i].m);
    EXPECT_EQ(rots[i].proper(), i < kProperRotations) << i;
    EXPECT_EQ(rotation_index(rots[i]), i);
  }
  EXPECT_EQ(seen.size(), 48u);
  EXPECT_EQ(rots[0].apply({1, 2, 3}), (Cell{1, 2, 3}));
}

TEST(Rotations, ProperOnesFormAGroup) {
  const auto& rots = all_rotations();
  for (int a = 0; a < kProperRotations; ++a) {
    EXPECT_EQ(compose(rots[a], inverse(rots[a])), rots[0]);
    for (int b = 0; b < kProperRotations; ++b) {
      int c = rotation_index(compose(rots[a], rots[b]));
      ASSERT_GE(c, 0);
      EXPECT_LT(c, kProperRotations);
    }
  }
}

TEST(Rotations, AxisTurnsFollowTheRightHandRule) {
  EXPECT_EQ(axis_turn(2, 1).apply({1, 0, 0}), (Cell{0, 1, 0}));  // x -> y about z
  EXPECT_EQ(axis_turn(0, 1).apply({0, 1, 0}), (Cell{0, 0, 1}));  // y -> z about x
  EXPECT_EQ(axis_turn(1, 1).apply({0, 0, 1}), (Cell{1, 0, 0}));  // z -> x about y
  EXPECT_EQ(axis_turn(1, -1).apply({0, 0, 1}), (Cell{-1, 0, 0}));
  EXPECT_EQ(axis_turn(2, 4), all_rotations()[0]);
  EXPECT_EQ(compose(axis_turn(0, 1), axis_turn(0, 3)), all_rotations()[0]);
}

TEST(Orientations, CountsOfTheSomaParts) {
  // Distinct orientations under the 24 proper rotations: 24 / |symmetry group of the part|.
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).size(), 12u);             // vee
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}).size(), 24u);  // ell
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}).size(), 12u);  // tee
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}}).size(), 12u);  // zed
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}).size(), 8u);   // fork3
  EXPECT_EQ(orientations({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}).size(), 12u);  // left
}

TEST(Orientations, EquivalentRotationsPartitionAndReproduceTheCells) {
  const Cells tee = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  std::set<int> all;
  for (const Orientation& o : orientations(tee)) {
    EXPECT_EQ(o.rotations.size(), 2u);
    for (int r : o.rotations) {
      EXPECT_TRUE(all.insert(r).second);
      EXPECT_EQ(normalize(rotate(tee, all_rotations()[r])), o.cells);
    }
  }
  EXPECT_EQ(all.size(), 24u);
  EXPECT_EQ(orientations(tee)[0].cells, normalize(tee));
}

TEST(Cells, NormalizeConnectedCongruentMirror) {
  const Cells left = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}};
  const Cells right = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}};
  EXPECT_EQ(normalize(translate(left, {5, -3, 2})), normalize(left));
  EXPECT_TRUE(face_connected(left));
  EXPECT_FALSE(face_connected({{0, 0, 0}, {1, 1, 0}}));
  EXPECT_FALSE(congruent(left, right));
  EXPECT_TRUE(mirror_congruent(left, right));
  EXPECT_TRUE(congruent(left, translate(rotate(left, all_rotations()[7]), {3, 3, 3})));
  EXPECT_FALSE(mirror_congruent(left, left));
  EXPECT_EQ(to_string(Cell{1, -2, 3}), "(1,-2,3)");
}

}  // namespace
}  // namespace somaplan
