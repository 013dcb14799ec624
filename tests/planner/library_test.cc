// The shipped library's integrity: puzzles are valid part sets, every figure is a valid target
// of its puzzle, names are unique and found case-insensitively, counts are sourced.
#include "somaplan/input/library.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "process.h"
#include "somaplan/input/io.h"

namespace somaplan {
namespace {

TEST(Library, PuzzlesAreValidPartSets) {
  const std::map<std::string, int> volumes = {
      {"soma", 27}, {"bedlam", 64}, {"diabolical", 27}, {"slothouber_graatsma", 27}};
  ASSERT_EQ(puzzles().size(), volumes.size());
  for (const Puzzle& p : puzzles()) {
    ASSERT_TRUE(volumes.count(p.name)) << p.name;
    EXPECT_EQ(volume(p.parts), volumes.at(p.name)) << p.name;
    EXPECT_FALSE(p.description.empty());
    EXPECT_FALSE(p.source.empty());
    std::set<std::string> names;
    for (const Part& part : p.parts) {
      EXPECT_TRUE(names.insert(part.name).second) << p.name << " " << part.name;
      EXPECT_TRUE(face_connected(part.cells)) << p.name << " " << part.name;
      EXPECT_EQ(part.cells, normalize(part.cells)) << p.name << " " << part.name;
    }
  }
  EXPECT_EQ(find_puzzle("soma")->parts.size(), 7u);
  EXPECT_EQ(find_puzzle("Bedlam")->parts.size(), 13u);
  EXPECT_EQ(find_puzzle("DIABOLICAL")->parts.size(), 6u);
  EXPECT_EQ(find_puzzle("slothouber_graatsma")->parts.size(), 9u);
  EXPECT_EQ(find_puzzle("nope"), nullptr);
}

TEST(Library, SomaPuzzleIsRulesSet) {
  const PartSet& p = find_puzzle("soma")->parts;
  const PartSet rules = soma_parts();
  ASSERT_EQ(p.size(), rules.size());
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].name, rules[i].name);
    EXPECT_EQ(p[i].cells, rules[i].cells);
  }
}

TEST(Library, BedlamPartsAreTwelvePentacubesAndOneTetracube) {
  int five = 0, four = 0;
  for (const Part& part : find_puzzle("bedlam")->parts) {
    five += part.cells.size() == 5;
    four += part.cells.size() == 4;
  }
  EXPECT_EQ(five, 12);
  EXPECT_EQ(four, 1);
  // No two Bedlam parts are the same shape.
  const PartSet& p = find_puzzle("bedlam")->parts;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      EXPECT_FALSE(congruent(p[i].cells, p[j].cells)) << p[i].name << " " << p[j].name;
}

TEST(Library, EveryFigureIsAValidTargetOfItsPuzzle) {
  std::set<std::string> names;
  for (const Figure& f : figures()) {
    SCOPED_TRACE(f.name);
    EXPECT_TRUE(names.insert(f.name).second);
    EXPECT_EQ(f.shape.name, f.name);
    const Puzzle* p = find_puzzle(f.puzzle);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(static_cast<int>(f.shape.cells.size()), volume(p->parts));
    EXPECT_EQ(f.shape.cells, normalize(f.shape.cells));
    EXPECT_NO_THROW(validate(f.shape, p->parts, kDefaultMaxCells));
    EXPECT_FALSE(f.source.empty());
    // The compiled-in text round-trips through the writer.
    EXPECT_EQ(parse_shape_text(format_shape_text(f.shape.cells)).cells, f.shape.cells);
  }
}

TEST(Library, CountsAreSourcedAndOrdered) {
  int with_counts = 0;
  for (const Figure& f : figures()) {
    SCOPED_TRACE(f.name);
    EXPECT_EQ(f.has_published_count, !f.counts.empty());
    if (f.counts.empty()) continue;
    ++with_counts;
    EXPECT_EQ(f.published_count, f.counts[0].value);
    EXPECT_EQ(f.count_kind, f.counts[0].kind);
    uint64_t fixed = 0, rotation = 0, both = 0;
    for (const PublishedCount& c : f.counts) {
      EXPECT_FALSE(c.source.empty());
      (c.kind == CountKind::fixed      ? fixed
       : c.kind == CountKind::rotation ? rotation
                                       : both) = c.value;
    }
    // Classes under a larger group are never more numerous.
    if (fixed && rotation) {
      EXPECT_LE(rotation, fixed);
    }
    if (rotation && both) {
      EXPECT_LE(both, rotation);
    }
    if (fixed && both) {
      EXPECT_LE(both, fixed);
    }
  }
  EXPECT_GE(with_counts, 30);
}

TEST(Library, CubeIsTheSomaCube) {
  const Figure* cube = find_figure("Cube");
  ASSERT_NE(cube, nullptr);
  EXPECT_EQ(cube->puzzle, "soma");
  EXPECT_EQ(cube->shape.cells.size(), 27u);
  const Box b = bounding_box(cube->shape.cells);
  EXPECT_EQ(b.max, (Cell{2, 2, 2}));
  EXPECT_EQ(cube->published_count, 240u);
  EXPECT_EQ(cube->count_kind, CountKind::rotation_reflection);
  bool fixed = false;
  for (const PublishedCount& c : cube->counts)
    fixed = fixed || (c.kind == CountKind::fixed && c.value == 11520);
  EXPECT_TRUE(fixed);
  EXPECT_EQ(find_figure("BEDLAM")->shape.cells.size(), 64u);
  EXPECT_EQ(find_figure("no such figure"), nullptr);
  EXPECT_STREQ(to_string(CountKind::rotation), "rotation");
}

// The real CLI: `somaplan figures --json` lists every figure with its counts, and
// `somaplan figures cube` draws the cube in the text format, which reads back.
std::string run(const std::string& args, int* status) {
  const testing::Result r = testing::run(testing::command("somaplan", args));
  *status = r.status;
  return r.out;
}

TEST(FiguresCommand, ListsAndDrawsTheLibrary) {
  if (!std::filesystem::exists(std::string(SOMAPLAN_BIN_DIR) + "/somaplan"))
    GTEST_SKIP() << "somaplan binary not built";
  int status = -1;
  const nlohmann::json j = nlohmann::json::parse(run("figures --json", &status));
  EXPECT_EQ(status, 0);
  ASSERT_EQ(j["figures"].size(), figures().size());
  ASSERT_EQ(j["puzzles"].size(), puzzles().size());
  bool cube = false;
  for (const auto& f : j["figures"]) {
    if (f["name"] != "cube") continue;
    cube = true;
    EXPECT_EQ(f["published_count"], 240);
    EXPECT_EQ(f["count_kind"], "rotation_reflection");
    EXPECT_EQ(f["volume"], 27);
  }
  EXPECT_TRUE(cube);
  const std::string drawn = run("figures CUBE", &status);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(parse_shape_text(drawn).cells, find_figure("cube")->shape.cells);
  run("figures no_such_figure", &status);
  EXPECT_EQ(status, 2);
}

}  // namespace
}  // namespace somaplan
