// RULES.md 2 and 6: stability, the default presentations, layout validation.
#include <gtest/gtest.h>

#include <algorithm>

#include "somaplan/core/errors.h"
#include "somaplan/input/library.h"
#include "somaplan/geometry/robot.h"

namespace somaplan {
namespace {

std::string error_code(const Layout& layout, const PartSet& parts) {
  try {
    validate_layout(layout, parts);
  } catch (const InputError& e) {
    return e.code() + " | " + e.what();
  }
  return "";
}

TEST(Stability, RulesSection6) {
  EXPECT_TRUE(stable_on_table({{0, 0, 0}}));
  EXPECT_TRUE(stable_on_table({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}));  // the presented vee
  // The zed standing on end: the centre lies on the footprint's edge, not strictly inside.
  EXPECT_FALSE(stable_on_table({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 2}}));
  // Overhanging: the centre (1.25, 0.5) is outside the footprint [0,1] x [0,1].
  EXPECT_FALSE(stable_on_table({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}}));
  // The zed on its long edge (RULES.md 2): centre (1.5, 0.5) strictly inside [0,2] x [0,1].
  EXPECT_TRUE(stable_on_table({{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}}));
  // A diagonal footprint: the hull of two squares touching at a corner contains the centre.
  EXPECT_TRUE(stable_on_table({{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
}

TEST(DefaultLayout, SomaIsTheTableOfSection2) {
  PartSet parts = soma_parts();
  Layout l = default_layout(parts);
  ASSERT_EQ(l.size(), 7u);
  auto find = [&](const std::string& name) {
    auto it =
        std::find_if(l.begin(), l.end(), [&](const Presentation& p) { return p.part == name; });
    EXPECT_NE(it, l.end()) << name;
    return *it;
  };
  EXPECT_EQ(find("left").location, "b1");
  EXPECT_EQ(find("vee").location, "b2");
  EXPECT_EQ(find("ell").location, "b3");
  EXPECT_EQ(find("fork3").location, "b4");
  EXPECT_EQ(find("tee").location, "b5");
  EXPECT_EQ(find("zed").location, "b6");
  EXPECT_EQ(find("right").location, "b7");
  EXPECT_EQ(find("zed").cells, (Cells{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {2, 0, 1}}));
  EXPECT_EQ(find("tee").cells, (Cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}}));
  EXPECT_EQ(error_code(l, parts), "");
}

// For other sets: stable, congruent, isolated cubie up wherever the part has such a pose.
TEST(DefaultLayout, OtherPuzzlesFollowSection2) {
  for (const char* name : {"bedlam", "diabolical", "slothouber_graatsma"}) {
    const Puzzle* pz = find_puzzle(name);
    ASSERT_NE(pz, nullptr) << name;
    Layout l = default_layout(pz->parts);
    ASSERT_EQ(l.size(), pz->parts.size());
    EXPECT_EQ(error_code(l, pz->parts), "") << name;
    for (size_t i = 0; i < l.size(); ++i) {
      std::string location = "b";  // appended: "b" + std::string trips GCC 12's -Wrestrict
      location += std::to_string(i + 1);
      EXPECT_EQ(l[i].location, location);
      bool isolated_exists = false;
      for (const Orientation& o : orientations(pz->parts[i].cells)) {
        int top = bounding_box(o.cells).max.z;
        int n = static_cast<int>(
            std::count_if(o.cells.begin(), o.cells.end(), [&](Cell c) { return c.z == top; }));
        isolated_exists |= top > 0 && n == 1 && stable_on_table(o.cells);
      }
      int top = bounding_box(l[i].cells).max.z;
      int n = static_cast<int>(
          std::count_if(l[i].cells.begin(), l[i].cells.end(), [&](Cell c) { return c.z == top; }));
      if (isolated_exists) {
        EXPECT_TRUE(top > 0 && n == 1) << name << " " << l[i].part;
      }
    }
  }
}

TEST(ValidateLayout, NamesThePartOnEachDefect) {
  PartSet parts = soma_parts();
  Layout good = default_layout(parts);

  Layout missing(good.begin() + 1, good.end());
  EXPECT_NE(error_code(missing, parts).find("missing_presentation"), std::string::npos);
  EXPECT_NE(error_code(missing, parts).find(good[0].part), std::string::npos);

  Layout twice = good;
  twice.push_back(good[2]);
  EXPECT_NE(error_code(twice, parts).find("duplicate_presentation"), std::string::npos);

  Layout wrong = good;
  wrong[0].cells = good[1].cells.size() == good[0].cells.size() ? good[3].cells : good[1].cells;
  if (congruent(sorted(wrong[0].cells), parts[0].cells)) wrong[0].cells = {{0, 0, 0}, {0, 0, 1}};
  EXPECT_NE(error_code(wrong, parts).find("not_congruent"), std::string::npos);
  EXPECT_NE(error_code(wrong, parts).find(good[0].part), std::string::npos);

  Layout lifted = good;
  for (Cell& c : lifted[4].cells) c.z += 1;
  EXPECT_NE(error_code(lifted, parts).find("not_on_table"), std::string::npos);

  Layout unstable = good;
  auto zed = std::find_if(unstable.begin(), unstable.end(),
                          [](const Presentation& p) { return p.part == "zed"; });
  zed->cells = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 2}};
  std::string e = error_code(unstable, parts);
  EXPECT_NE(e.find("unstable_presentation"), std::string::npos) << e;
  EXPECT_NE(e.find("zed"), std::string::npos);

  Layout stranger = good;
  stranger[0].part = "wombat";
  EXPECT_NE(error_code(stranger, parts).find("unknown_part"), std::string::npos);
}

}  // namespace
}  // namespace somaplan
