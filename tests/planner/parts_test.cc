// Parts and validate(): the Soma set of RULES.md, mirror partners, and every refusal of
// validate() with the part or cell it names.
#include "somaplan/geometry/parts.h"

#include <gtest/gtest.h>

#include <functional>

#include "somaplan/core/errors.h"
#include "somaplan/input/library.h"

namespace somaplan {
namespace {

void expect_error(const std::function<void()>& f, const std::string& code,
                  const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << code;
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(std::string(e.what()), what);
  }
}

Shape cube3() {
  Shape s{"cube", {}};
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) s.cells.push_back({x, y, z});
  return s;
}

TEST(SomaParts, NamesAndCellsAsRulesSection1) {
  const PartSet p = soma_parts();
  ASSERT_EQ(p.size(), 7u);
  const char* names[] = {"vee", "ell", "tee", "zed", "fork3", "left", "right"};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(p[i].name, names[i]);
  // The table of RULES.md, sorted as normalize() sorts (z, y, x).
  EXPECT_EQ(p[0].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(p[1].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(p[2].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}));
  EXPECT_EQ(p[3].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {2, 1, 0}}));
  EXPECT_EQ(p[4].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
  EXPECT_EQ(p[5].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 1}}));
  EXPECT_EQ(p[6].cells, (Cells{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}));
  for (const Part& part : p) {
    EXPECT_EQ(part.cells, normalize(part.cells)) << part.name;
    EXPECT_TRUE(face_connected(part.cells)) << part.name;
  }
  EXPECT_EQ(volume(p), 27);
}

TEST(MirrorPartners, SomaSwapsLeftAndRight) {
  EXPECT_EQ(mirror_partners(soma_parts()), (std::vector<int>{0, 1, 2, 3, 4, 6, 5}));
}

TEST(MirrorPartners, MissingMirrorIsMinusOneAndRepeatsPairOneToOne) {
  PartSet only_left = {soma_parts()[5], soma_parts()[0]};
  EXPECT_EQ(mirror_partners(only_left), (std::vector<int>{-1, 1}));
  const Part l = soma_parts()[5], r = soma_parts()[6];
  EXPECT_EQ(mirror_partners({l, l, r, r, l}), (std::vector<int>{2, 3, 0, 1, -1}));
}

TEST(MirrorPartners, BedlamHasChiralPartsWithoutPartners) {
  // Bedlam: F, X, W (flat) and M, B, C (each has a mirror plane) are their own mirror images;
  // H, L, S, E, I, T and Z are chiral and their mirror images are not in the set, so no
  // reflection is a symmetry of a Bedlam problem.
  const Puzzle* bedlam = find_puzzle("bedlam");
  ASSERT_NE(bedlam, nullptr);
  EXPECT_EQ(mirror_partners(bedlam->parts),
            (std::vector<int>{0, 1, 2, 3, 4, -1, -1, -1, 8, -1, -1, -1, -1}));
}

TEST(MirrorPartners, FlatAndRepeatedPartsMapToThemselves) {
  for (const char* name : {"diabolical", "slothouber_graatsma"}) {
    const PartSet& parts = find_puzzle(name)->parts;
    const std::vector<int> m = mirror_partners(parts);
    for (size_t i = 0; i < m.size(); ++i) EXPECT_EQ(m[i], static_cast<int>(i)) << name;
  }
}

TEST(Validate, AcceptsTheCube) {
  EXPECT_NO_THROW(validate(cube3(), soma_parts(), kDefaultMaxCells));
}

TEST(Validate, VolumeMismatchGivesBothNumbers) {
  Shape t = cube3();
  t.cells.pop_back();
  expect_error([&] { validate(t, soma_parts(), kDefaultMaxCells); }, "volume_mismatch",
               "target: has 26 cells but the parts have 27");
}

TEST(Validate, PartErrorsNameThePart) {
  PartSet p = soma_parts();
  p[1].cells = {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {0, 1, 0}};
  expect_error([&] { validate(cube3(), p, kDefaultMaxCells); }, "not_connected",
               "part 'ell': is not face-connected: cell (3,0,0) is not joined to (0,0,0)");
  p = soma_parts();
  p[6].name = "left";
  expect_error([&] { validate(cube3(), p, kDefaultMaxCells); }, "duplicate_part",
               "part 'left': two parts are named 'left'");
  p = soma_parts();
  p[2].cells.push_back({1, 0, 0});
  expect_error([&] { validate(cube3(), p, kDefaultMaxCells); }, "duplicate_cell",
               "part 'tee': cell (1,0,0) is listed twice (cells 1 and 4)");
  p = soma_parts();
  p[0].cells.clear();
  expect_error([&] { validate(cube3(), p, kDefaultMaxCells); }, "empty_part",
               "part 'vee': has no cells");
  expect_error([&] { validate(cube3(), {}, kDefaultMaxCells); }, "empty_part_set",
               "parts: the part set has no parts");
  p = soma_parts();
  p[0].cells = {{0, 0, 0}, {1, 0, 0}, {0, 1, 2000}};
  expect_error([&] { validate(cube3(), p, kDefaultMaxCells); }, "out_of_range",
               "part 'vee': cell (0,1,2000) is out of range: coordinates must lie within +-1000");
}

TEST(Validate, TargetErrorsAndLimits) {
  Shape t = cube3();
  t.cells[26] = t.cells[0];
  expect_error([&] { validate(t, soma_parts(), kDefaultMaxCells); }, "duplicate_cell",
               "target: cell (0,0,0) is listed twice (cells 0 and 26)");
  expect_error([&] { validate(Shape{}, soma_parts(), kDefaultMaxCells); }, "empty_shape",
               "target: has no cells");
  expect_error([&] { validate(cube3(), soma_parts(), 20); }, "too_many_cells",
               "parts: the parts have 27 cells; the limit is 20");
  Shape lifted = cube3();
  for (Cell& c : lifted.cells) c.z += 1;
  expect_error([&] { validate(lifted, soma_parts(), kDefaultMaxCells); }, "not_on_table",
               "target: the lowest layer is at z = 1; a target stands on the table, so its "
               "lowest layer must be z = 0");
}

}  // namespace
}  // namespace somaplan
