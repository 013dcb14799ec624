// The census of the 3x3x3 cube against RULES.md 8's reference figures.
#include <gtest/gtest.h>

#include "somaplan/assemble/assembly.h"
#include "somaplan/input/library.h"

namespace somaplan {
namespace {

Shape cube() {
  const Figure* f = find_figure("cube");
  EXPECT_NE(f, nullptr);
  return f->shape;
}

TEST(Census, CubeMatchesRulesSection8) {
  PartSet parts = soma_parts();
  Census c = census(cube(), parts, default_layout(parts), RobotSettings{}, nullptr);
  EXPECT_EQ(c.fixed_solutions, 11520u);
  EXPECT_EQ(c.put_graspable_no_push, 0u);
  EXPECT_EQ(c.put_graspable_with_push, 6984u);
  ASSERT_EQ(c.assemblable.size(), 3u);
  EXPECT_EQ(c.assemblable[0], 0u);
  EXPECT_EQ(c.assemblable[1], 4064u);
  EXPECT_EQ(c.assemblable[2], 4704u);
  EXPECT_EQ(c.pad_cycle, 0u);
  uint64_t total = 0;
  for (uint64_t f : c.failures) total += f;
  EXPECT_EQ(total, c.fixed_solutions);
  EXPECT_EQ(c.failures[static_cast<int>(Failure::none)], c.assemblable[2]);
  EXPECT_EQ(c.failures[static_cast<int>(Failure::bored)], 0u);
}

}  // namespace
}  // namespace somaplan
