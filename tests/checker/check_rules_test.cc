// The checker's own geometry and the rules no whole plan reaches on its own (check.cc explains
// why 4.1 path and the put grasp's top layer are implied by earlier rules), called directly.
#include "check/check_rules.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "somaplan/geometry/geometry.h"
#include "somaplan/geometry/parts.h"
#include "somaplan/geometry/robot.h"

namespace somaplan::check {
namespace {

bool same(const Rotation& a, const Rotation& b) {
  return a.m == b.m;
}

TEST(CheckGeometry, QuarterTurnsFollowTheDocumentedRightHandRule) {
  // docs/plan-format.md: R(x,1): (x,y,z) -> (x,-z,y); R(y,1): -> (z,y,-x); R(z,1): -> (-y,x,z).
  const Cell c{1, 2, 3};
  EXPECT_EQ(quarter_turn(0, 1).apply(c), (Cell{1, -3, 2}));
  EXPECT_EQ(quarter_turn(1, 1).apply(c), (Cell{3, 2, -1}));
  EXPECT_EQ(quarter_turn(2, 1).apply(c), (Cell{-2, 1, 3}));
  EXPECT_EQ(quarter_turn(0, -1).apply(c), (Cell{1, 3, -2}));
  EXPECT_EQ(quarter_turn(2, 4).apply(c), c);
}

TEST(CheckGeometry, QuarterTurnsAgreeWithGeometryAxisTurn) {
  // The planner uses geometry.h's axis_turn; the referee has its own. They must agree.
  for (int axis = 0; axis < 3; ++axis)
    for (int q = -2; q <= 4; ++q)
      EXPECT_TRUE(same(quarter_turn(axis, q), axis_turn(axis, q))) << axis << " " << q;
}

TEST(CheckGeometry, TwentyFourDistinctProperRotations) {
  const auto& rs = proper_rotations();
  EXPECT_TRUE(same(rs[0], quarter_turn(0, 0)));
  std::set<std::array<std::array<int8_t, 3>, 3>> seen;
  for (const Rotation& r : rs) {
    seen.insert(r.m);
    const auto& m = r.m;
    const int det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                    m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                    m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    EXPECT_EQ(det, 1);
  }
  EXPECT_EQ(seen.size(), 24u);
}

TEST(CheckGeometry, CongruenceIsProperRotationAndTranslation) {
  const PartSet soma = soma_parts();
  auto find = [&](const std::string& name) {
    return *std::find_if(soma.begin(), soma.end(), [&](const Part& p) { return p.name == name; });
  };
  Cells a, b;
  const Part left = find("left"), right = find("right"), ell = find("ell");
  EXPECT_FALSE(congruent_to_part(left.cells, right.cells, a, b));  // mirror images
  EXPECT_TRUE(congruent_to_part(left.cells, left.cells, a, b));
  // ell standing: (5,5,0) (5,5,1) (5,5,2) (5,6,0)
  EXPECT_TRUE(congruent_to_part(ell.cells, {{5, 5, 0}, {5, 5, 1}, {5, 5, 2}, {5, 6, 0}}, a, b));
  EXPECT_FALSE(congruent_to_part(ell.cells, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, a, b));
  // Every orientation of every Soma part is congruent to it.
  for (const Part& p : soma)
    for (const Rotation& r : proper_rotations()) {
      Cells turned;
      for (Cell c : p.cells) turned.push_back(r.apply(c) + Cell{3, -2, 7});
      EXPECT_TRUE(congruent_to_part(p.cells, turned, a, b)) << p.name;
    }
}

TEST(CheckGeometry, StabilityIsStrict) {
  EXPECT_TRUE(stable_resting({{0, 0, 0}}));
  EXPECT_TRUE(stable_resting({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}}));  // centre x 5/6 inside [0,1]
  // The centre lies exactly on the foot's edge (x = 1): not strictly inside.
  EXPECT_FALSE(stable_resting({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 2}}));
  EXPECT_FALSE(stable_resting({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}}));  // x 1.25
  // The hull, not the squares: a centre over the gap between two feet is still inside.
  EXPECT_TRUE(stable_resting({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}}));
}

TEST(CheckGeometry, RulesDefaultPresentationsAreStable) {
  // RULES.md 2's table, each resting on z = 0.
  const std::vector<Cells> presented = {
      {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}},
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}},
  };
  for (const Cells& c : presented) EXPECT_TRUE(stable_resting(c)) << to_string(c[0]);
}

TEST(CheckGeometry, StabilityAgreesWithTheRobotModel) {
  // robot.h's stable_on_table is the planner's; the referee's is written separately. Over every
  // resting orientation of every Soma part they must agree.
  Cells scratch;
  int stable = 0, total = 0;
  for (const Part& p : soma_parts())
    for (const Rotation& r : proper_rotations()) {
      Cells turned;
      for (Cell c : p.cells) turned.push_back(r.apply(c));
      normalized(turned, scratch);
      EXPECT_EQ(stable_resting(scratch), stable_on_table(scratch)) << p.name;
      stable += stable_resting(scratch);
      ++total;
    }
  EXPECT_EQ(total, 7 * 24);
  EXPECT_GT(stable, 0);
  EXPECT_LT(stable, total);
}

// ---- Rules reached only through direct calls ----

TEST(CheckRules, Rule4_1PathBlockedByACubicleAbove) {
  const PartSet parts = {{"a", {{0, 0, 0}}}, {"b", {{0, 0, 0}}}};
  Assemblage a({{0, 0, 0}, {0, 0, 1}}, parts);
  a.add({{0, 0, 1}}, 0);
  const auto v = rule4_1_path({{0, 0, 0}}, a);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "4.1 path");
  EXPECT_EQ(v->cells, (Cells{{0, 0, 1}, {0, 0, 0}}));
  EXPECT_FALSE(rule4_1_path({{1, 0, 0}}, a));
}

TEST(CheckRules, Rule4_3PutGraspOutsideTheTopLayer) {
  const PartSet parts = {{"a", {{0, 0, 0}, {0, 0, 1}}}};
  Assemblage a({{0, 0, 0}, {0, 0, 1}}, parts);
  const auto v = rule4_3_fingers({{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, FingerAxis::x}, a);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "4.3 fingers");
  EXPECT_NE(v->message.find("top layer"), std::string::npos) << v->message;
  EXPECT_FALSE(rule4_3_fingers({{0, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, FingerAxis::x}, a));
}

// A monomino put at (1,0,0) after a push from (2,0,0) along +x.
Step pushed_monomino() {
  Step s;
  s.part = "m";
  s.final_cells = {{1, 0, 0}};
  s.put_grasp = {{1, 0, 0}, FingerAxis::x};
  s.push = Push{FingerAxis::x, 1, {{2, 0, 0}}};
  return s;
}

TEST(CheckRules, Rule4PushDisplacedGraspFingerBlocked) {
  const PartSet parts = {{"wall", {{0, 0, 0}}}, {"m", {{0, 0, 0}}}};
  Assemblage a({{1, 0, 0}, {3, 0, 0}}, parts);
  a.add({{3, 0, 0}}, 0);
  const auto v = rule4_push(pushed_monomino(), true, RobotSettings{}, a);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "4 push fingers");
  EXPECT_NE(v->message.find("occupied by wall"), std::string::npos) << v->message;
}

TEST(CheckRules, Rule4PushDisplacedPathBlocked) {
  const PartSet parts = {{"roof", {{0, 0, 0}}}, {"m", {{0, 0, 0}}}};
  Assemblage a({{1, 0, 0}, {2, 0, 1}}, parts);
  a.add({{2, 0, 1}}, 0);
  const auto v = rule4_push(pushed_monomino(), true, RobotSettings{}, a);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "4 push path");
}

TEST(CheckRules, Rule4PushDisplacedGripperClearance) {
  const PartSet parts = {{"tower", {{0, 0, 0}}}, {"m", {{0, 0, 0}}}};
  Assemblage a({{1, 0, 0}, {5, 5, 1}}, parts);
  a.add({{5, 5, 1}}, 0);
  const auto v = rule4_push(pushed_monomino(), true, RobotSettings{}, a);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "4 push clearance");
  // With nothing in the way the push is fine, support or not.
  Assemblage empty({{1, 0, 0}}, parts);
  EXPECT_FALSE(rule4_push(pushed_monomino(), true, RobotSettings{}, empty));
}

TEST(CheckRules, Rule7OffsetsFollowTheLongestChain) {
  // a b c in a row along x: x-offsets 0, 1, 2. d lies on a's and b's +y sides: no other part
  // touches its -x faces (x-offset 0), a and b touch its -y faces (y-offset 1 + 0).
  const Cells a{{0, 0, 0}}, b{{1, 0, 0}}, c{{2, 0, 0}}, d{{0, 1, 0}, {1, 1, 0}};
  std::vector<std::pair<int, int>> offsets;
  ASSERT_FALSE(rule7_pad_offsets({&a, &b, &c, &d}, {"a", "b", "c", "d"}, offsets));
  EXPECT_EQ(offsets, (std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {2, 0}, {0, 1}}));
  // e on c's +x side and on d's +x side: 1 + max(2, 0) = 3.
  const Cells e{{3, 0, 0}, {2, 1, 0}};
  ASSERT_FALSE(rule7_pad_offsets({&a, &b, &c, &d, &e}, {"a", "b", "c", "d", "e"}, offsets));
  EXPECT_EQ(offsets[4], (std::pair<int, int>{3, 1}));
}

TEST(CheckRules, Rule7InterlockedPartsCannotBeSpaced) {
  // p touches q's -x faces at (1,0,0) | (0,0,0); q touches p's -x faces at (1,0,1) | (0,0,1).
  const Cells p{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};
  const Cells q{{0, 0, 1}, {0, -1, 1}, {0, -1, 0}, {1, -1, 0}, {1, 0, 0}};
  std::vector<std::pair<int, int>> offsets;
  const auto v = rule7_pad_offsets({&p, &q}, {"p", "q"}, offsets);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->rule, "7 cycle");
  EXPECT_NE(v->message.find("p q"), std::string::npos) << v->message;
  EXPECT_NE(v->message.find("along x"), std::string::npos) << v->message;
}

}  // namespace
}  // namespace somaplan::check
