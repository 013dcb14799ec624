// The layered text and JSON readers: every error code with its exact place and words, round
// trips, and the size bounds that keep hostile input cheap.
#include "somaplan/input/io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "somaplan/core/errors.h"
#include "somaplan/input/read_text.h"

namespace somaplan {
namespace {

// Runs f, which must throw InputError with exactly this code, where and message.
void expect_error(const std::function<void()>& f, const std::string& code, const std::string& where,
                  const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no error; expected " << code;
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_EQ(std::string(e.what()), where.empty() ? message : where + ": " + message);
  }
}

Cells cube3() {
  Cells c;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) c.push_back({x, y, z});
  return c;
}

// --- text -------------------------------------------------------------------------------------

TEST(ShapeText, CubeIsThreeLayersOfNine) {
  const Shape s = parse_shape_text("###\n###\n###\n\n###\n###\n###\n\n###\n###\n###\n", "cube");
  EXPECT_EQ(s.name, "cube");
  EXPECT_EQ(s.cells, cube3());
}

TEST(ShapeText, FirstRowIsFarSideBottomLayerFirst) {
  // An L seen from above: the far row (y = 1) has one cubie at x = 0. On layer 1 the far row
  // has one cubie at x = 2.
  const Shape s = parse_shape_text("#..\n###\n\n..#\n...\n");
  EXPECT_EQ(s.cells, (Cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 1, 1}}));
}

TEST(ShapeText, LettersDigitsSpacesCommentsAndCrlf) {
  const Shape s =
      parse_shape_text("// a comment\r\n; another\r\n a B\r\n 7 .\r\n\r\n\r\n\t# .\r\n. .  \r\n");
  EXPECT_EQ(s.cells, (Cells{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 1, 1}}));
}

TEST(ShapeText, CommentLinesNeitherSeparateLayersNorCount) {
  const Shape s = parse_shape_text("##\n// between rows\n##\n");
  EXPECT_EQ(s.cells.size(), 4u);
  EXPECT_EQ(bounding_box(s.cells).max.z, 0);
}

TEST(ShapeText, RoundTripsThroughFormat) {
  const Cells shapes[] = {
      cube3(),
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {2, 0, 1}},
      // Not normalized: the text gives the normalized cells back.
      {{5, -3, 2}, {6, -3, 2}, {6, -2, 2}, {6, -2, 3}},
  };
  for (const Cells& c : shapes) {
    const std::string text = format_shape_text(c);
    EXPECT_EQ(parse_shape_text(text).cells, normalize(c)) << text;
    EXPECT_EQ(format_shape_text(parse_shape_text(text).cells), text);
  }
  EXPECT_EQ(format_shape_text({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}), "#.\n##\n\n..\n#.\n");
}

TEST(ShapeText, EmptyInputIsEmptyShape) {
  expect_error([] { parse_shape_text(""); }, "empty_shape", "", "the text holds no cubie");
  expect_error([] { parse_shape_text("\n  \n// only a comment\n"); }, "empty_shape", "",
               "the text holds no cubie");
  expect_error([] { parse_shape_text("...\n...\n"); }, "empty_shape", "",
               "the text holds no cubie");
}

TEST(ShapeText, UnknownCharacterNamesLineAndColumn) {
  expect_error([] { parse_shape_text("##\n#?\n"); }, "bad_character", "line 2, column 2",
               "unexpected character '?'; a row holds '#', a letter or a digit for a cubie and "
               "'.' for empty");
  expect_error([] { parse_shape_text("#\x01"); }, "bad_character", "line 1, column 2",
               "unexpected character 0x01; a row holds '#', a letter or a digit for a cubie and "
               "'.' for empty");
}

TEST(ShapeText, RaggedRows) {
  expect_error([] { parse_shape_text("###\n##\n"); }, "ragged_rows", "line 2, column 3",
               "row has 2 cells; the first row (line 1) has 3");
  expect_error([] { parse_shape_text("##\n###\n"); }, "ragged_rows", "line 2, column 3",
               "row has more than 2 cells; the first row (line 1) has 2");
  // Across layers too.
  expect_error([] { parse_shape_text("##\n\n#\n"); }, "ragged_rows", "line 3, column 2",
               "row has 1 cells; the first row (line 1) has 2");
}

TEST(ShapeText, RaggedLayers) {
  expect_error([] { parse_shape_text("##\n##\n\n##\n"); }, "ragged_layers", "line 4, column 1",
               "layer 2 has 1 rows; the first layer has 2");
}

TEST(ShapeText, EmptyLayerWouldFloat) {
  expect_error([] { parse_shape_text("##\n\n..\n\n##\n"); }, "empty_layer", "line 3, column 1",
               "layer 2 (z = 1) has no cubie; every layer must rest on the one below");
}

TEST(ShapeText, TooManyCellsDefaultAndPassedLimit) {
  std::string big;
  for (int i = 0; i < kDefaultMaxCells + 1; ++i) big += '#';
  expect_error([&] { parse_shape_text(big); }, "too_many_cells", "line 1, column 513",
               "more than 512 cubies; the limit is 512");
  ParseLimits small;
  small.max_cells = 4;
  expect_error([&] { parse_shape_text("###\n###\n", "", small); }, "too_many_cells",
               "line 2, column 2", "more than 4 cubies; the limit is 4");
  EXPECT_EQ(parse_shape_text("##\n##\n", "", small).cells.size(), 4u);
}

TEST(ShapeText, TooLargeIsRefusedUnread) {
  const std::string huge(10 * 1024 * 1024, '.');
  const auto start = std::chrono::steady_clock::now();
  expect_error([&] { parse_shape_text(huge); }, "too_large", "",
               "input is 10485760 bytes; the limit is 262144");
  expect_error([&] { parse_shape(huge); }, "too_large", "",
               "input is 10485760 bytes; the limit is 262144");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(ShapeText, SparseWideTextDoesNotBuildAGrid) {
  // 200 KiB of dots with one cubie at the far end: refused as out of range, cheaply.
  std::string row(1500, '.');
  row.back() = '#';
  expect_error([&] { parse_shape_text(row); }, "out_of_range", "line 1, column 1002",
               "row is longer than 1001 cells");
}

TEST(LetteredText, LettersNameParts) {
  const LetteredShape s = parse_lettered_text("aab\nacb\n\n...\n..c\n");
  EXPECT_EQ(s.shape.cells.size(), 7u);
  ASSERT_EQ(s.parts.size(), 3u);
  EXPECT_EQ(s.parts.at('a'), (Cells{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  EXPECT_EQ(s.parts.at('c'), (Cells{{1, 0, 0}, {2, 0, 1}}));
  EXPECT_EQ(format_lettered_text(s.parts), "aab\nacb\n\n...\n..c\n");
}

TEST(LetteredText, HashNamesNoPart) {
  expect_error([] { parse_lettered_text("ab\n#b\n"); }, "bad_character", "line 2, column 1",
               "'#' names no part; in a lettered text each cubie is the letter or digit of its "
               "part");
}

TEST(LetteredText, PartsTextNormalizesAndChecksConnection) {
  const PartSet set = parse_parts_text("vv.\nv.e\n..e\n");
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[0].name, "e");
  EXPECT_EQ(set[0].cells, (Cells{{0, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(set[1].name, "v");
  EXPECT_EQ(set[1].cells, (Cells{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  expect_error([] { parse_parts_text("a.a\n"); }, "not_connected", "line 1, column 3",
               "part 'a' is not face-connected: this cubie (2,0,0) is not joined to (0,0,0)");
}

// --- JSON -------------------------------------------------------------------------------------

TEST(ShapeJson, ObjectAndBareArray) {
  const Shape a = parse_shape_json(R"({"name": "bar", "cells": [[2,0,0],[0,0,0],[1,0,0]]})");
  EXPECT_EQ(a.name, "bar");
  EXPECT_EQ(a.cells, (Cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));  // sorted
  const Shape b = parse_shape_json("[[0,0,0],[0,0,1]]", "given");
  EXPECT_EQ(b.name, "given");
  EXPECT_EQ(b.cells, (Cells{{0, 0, 0}, {0, 0, 1}}));
  EXPECT_EQ(parse_shape_json(R"({"cells": [[-5, 7, 0]]})", "kept").name, "kept");
}

TEST(ShapeJson, ParseShapeDetectsFormat) {
  EXPECT_EQ(parse_shape("  \n [[0,0,0]]").cells, (Cells{{0, 0, 0}}));
  EXPECT_EQ(parse_shape("\n{\"cells\": [[1,1,1]]}").cells, (Cells{{1, 1, 1}}));
  EXPECT_EQ(parse_shape("\n##\n").cells, (Cells{{0, 0, 0}, {1, 0, 0}}));
}

TEST(ShapeJson, WritersRoundTrip) {
  const Shape s{"cube", cube3()};
  EXPECT_EQ(parse_shape_json(shape_to_json(s).dump()).cells, s.cells);
  EXPECT_EQ(parse_shape_json(shape_to_json(s).dump()).name, "cube");
  EXPECT_EQ(cells_to_json({{1, -2, 3}}).dump(), "[[1,-2,3]]");
  EXPECT_EQ(cells_from_json(cells_to_json(cube3()), "cells"), cube3());
}

TEST(ShapeJson, SyntaxErrorHasLineAndColumn) {
  expect_error([] { parse_shape_json("{\"cells\": [\n  [0,0,0],\n  [1,0,0]\n  [2,0,0]]}"); },
               "json_syntax", "line 4, column 3",
               "syntax error while parsing array - unexpected '['; expected ']'");
  expect_error([] { parse_shape_json(""); }, "json_syntax", "line 1, column 1",
               "syntax error while parsing value - unexpected end of input; expected '[', '{', "
               "or a literal");
}

TEST(ShapeJson, CoordinateErrors) {
  expect_error([] { parse_shape_json(R"({"cells": [[0,0,0],[1.5,0,0]]})"); }, "not_integer",
               "cells[1][0]", "coordinate 1.5 is not an integer");
  expect_error([] { parse_shape_json(R"([[0,2.0,0]])"); }, "not_integer", "[0][1]",
               "coordinate 2.0 is not an integer; write it without a fraction or exponent");
  expect_error([] { parse_shape_json(R"([[0,0,"1"]])"); }, "wrong_type", "[0][2]",
               "expected an integer coordinate, got string");
  expect_error([] { parse_shape_json(R"([[0,0,1001]])"); }, "out_of_range", "[0][2]",
               "coordinate 1001 is out of range; coordinates lie within +-1000");
  expect_error([] { parse_shape_json(R"([[-2147483648,0,0]])"); }, "out_of_range", "[0][0]",
               "coordinate -2147483648 is out of range; coordinates lie within +-1000");
  expect_error([] { parse_shape_json(R"([[18446744073709551615,0,0]])"); }, "out_of_range",
               "[0][0]",
               "coordinate 18446744073709551615 is out of range; coordinates lie within +-1000");
  expect_error([] { parse_shape_json(R"([[1e300,0,0]])"); }, "out_of_range", "[0][0]",
               "coordinate 1e+300 is out of range; coordinates lie within +-1000");
  expect_error([] { parse_shape_json(R"([[1e400,0,0]])"); }, "json_syntax", "",
               "number overflow parsing '1e400'");
}

TEST(ShapeJson, CellArityAndType) {
  expect_error([] { parse_shape_json(R"({"cells": [[0,0,0],[1,0]]})"); }, "cell_arity", "cells[1]",
               "a cell is [x, y, z]; this one has 2 coordinates");
  expect_error([] { parse_shape_json(R"([[0,0,0,0]])"); }, "cell_arity", "[0]",
               "a cell is [x, y, z]; this one has 4 coordinates");
  expect_error([] { parse_shape_json(R"([7])"); }, "wrong_type", "[0]",
               "expected a cell [x, y, z], got number");
  expect_error([] { parse_shape_json(R"({"cells": {"x": 1}})"); }, "wrong_type", "cells",
               "expected an array of cells [[x,y,z], ...], got object");
  expect_error([] { parse_shape_json("42"); }, "wrong_type", "",
               "expected a shape {\"cells\": [[x,y,z], ...]} or an array of cells, got number");
}

TEST(ShapeJson, DuplicateCellNamesBoth) {
  expect_error([] { parse_shape_json(R"({"cells": [[0,0,0],[1,0,0],[0,0,0]]})"); },
               "duplicate_cell", "cells[2]", "cell (0,0,0) is listed twice; also at cells[0]");
}

TEST(ShapeJson, KeysEmptyAndSize) {
  expect_error([] { parse_shape_json(R"({"cels": []})"); }, "unknown_key", "cels",
               "unknown key \"cels\"; expected \"cells\", \"name\"");
  expect_error([] { parse_shape_json(R"({"name": "x"})"); }, "missing_key", "cells",
               "missing key \"cells\"");
  expect_error([] { parse_shape_json(R"({"cells": []})"); }, "empty_shape", "cells",
               "the shape has no cells");
  expect_error([] { parse_shape_json(R"({"cells": [[0,0,0]], "cells": [[1,0,0]]})"); },
               "duplicate_key", "", "key \"cells\" appears twice in one object");
  ParseLimits small;
  small.max_cells = 2;
  expect_error([&] { parse_shape_json("[[0,0,0],[1,0,0],[2,0,0]]", "", small); }, "too_many_cells",
               "", "holds 3 cells; the limit is 2");
  std::string many = "[";
  for (int i = 0; i < 600; ++i) many += (i ? ",[" : "[") + std::to_string(i) + ",0,0]";
  many += "]";
  expect_error([&] { parse_shape_json(many); }, "too_many_cells", "",
               "holds 600 cells; the limit is 512");
}

TEST(ShapeJson, DeepNestingIsNeitherCrashNorHang) {
  const std::string deep(200000, '[');
  try {
    parse_shape_json(deep);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.code(), "json_syntax");
  }
}

// --- part sets --------------------------------------------------------------------------------

TEST(PartsJson, ObjectFormKeepsOrderAndNormalizes) {
  const PartSet set =
      parse_parts_json(R"({"parts": {"zz": [[5,5,5],[6,5,5]], "aa": [[0,0,0],[0,1,0],[1,1,0]]}})");
  ASSERT_EQ(set.size(), 2u);
  EXPECT_EQ(set[0].name, "zz");
  EXPECT_EQ(set[0].cells, (Cells{{0, 0, 0}, {1, 0, 0}}));
  EXPECT_EQ(set[1].name, "aa");
}

TEST(PartsJson, ListFormsAndPuzzleNames) {
  const PartSet a = parse_parts_json(R"([{"name": "d", "cells": [[0,0,0],[0,0,1]]}])");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].cells, (Cells{{0, 0, 0}, {0, 0, 1}}));
  EXPECT_EQ(parse_parts_json(R"({"parts": [{"name": "d", "cells": [[0,0,0]]}]})").size(), 1u);
  const PartSet soma = parse_parts_json(R"("SOMA")");
  ASSERT_EQ(soma.size(), 7u);
  EXPECT_EQ(soma[5].name, "left");
  EXPECT_EQ(parse_parts_json(R"({"puzzle": "bedlam"})").size(), 13u);
  const PartSet some = parse_parts_json(R"({"puzzle": "soma", "parts": ["tee", "vee"]})");
  ASSERT_EQ(some.size(), 2u);
  EXPECT_EQ(some[0].name, "tee");
  EXPECT_EQ(some[1].cells, soma_parts()[0].cells);
  EXPECT_EQ(parse_parts_json(parts_to_json(soma_parts()).dump()).size(), 7u);
}

TEST(PartsJson, UnknownPuzzleAndPart) {
  expect_error([] { parse_parts_json(R"("somma")"); }, "unknown_puzzle", "",
               "no shipped puzzle is named 'somma' (known: soma, bedlam, diabolical, "
               "slothouber_graatsma)");
  expect_error([] { parse_parts_json(R"({"puzzle": "x"})"); }, "unknown_puzzle", "puzzle",
               "no shipped puzzle is named 'x' (known: soma, bedlam, diabolical, "
               "slothouber_graatsma)");
  expect_error([] { parse_parts_json(R"({"puzzle": "soma", "parts": ["vee", "vea"]})"); },
               "unknown_part", "parts[1]",
               "puzzle 'soma' has no part 'vea' (its parts: vee, ell, tee, zed, fork3, left, "
               "right)");
}

TEST(PartsJson, NotConnectedNamesPartAndCell) {
  expect_error([] { parse_parts_json(R"({"parts": {"ell": [[0,0,0],[1,0,0],[3,0,0]]}})"); },
               "not_connected", "parts.ell",
               "part 'ell' is not face-connected: cell (3,0,0) is not joined to (0,0,0)");
  // Touching along an edge only is not face-connected.
  expect_error([] { parse_parts_json(R"([{"name": "d", "cells": [[0,0,0],[1,1,0]]}])"); },
               "not_connected", "[0]",
               "part 'd' is not face-connected: cell (1,1,0) is not joined to (0,0,0)");
}

TEST(PartsJson, CellErrorsCarryThePartPath) {
  expect_error([] { parse_parts_json(R"({"parts": {"ell": [[0,0,0],[1,0,0],[0,0,0.5]]}})"); },
               "not_integer", "parts.ell[2][2]", "coordinate 0.5 is not an integer");
  expect_error([] { parse_parts_json(R"({"parts": {"ell": [[0,0,0],[0,0,0]]}})"); },
               "duplicate_cell", "parts.ell[1]",
               "cell (0,0,0) is listed twice; also at parts.ell[0]");
  expect_error([] { parse_parts_json(R"({"parts": {"ell": []}})"); }, "empty_part", "parts.ell",
               "the part has no cells");
  expect_error([] { parse_parts_json(R"([{"name": "a", "cells": [[0,0,0]]}, {"name": "b"}])"); },
               "missing_key", "[1].cells", "missing key \"cells\"");
}

TEST(PartsJson, NamesAndSetErrors) {
  expect_error(
      [] {
        parse_parts_json(R"([{"name": "a", "cells": [[0,0,0]]},
                                         {"name": "a", "cells": [[0,0,0]]}])");
      },
      "duplicate_part", "[1]", "two parts are named 'a'");
  expect_error([] { parse_parts_json(R"({"parts": {"a b": [[0,0,0]]}})"); }, "bad_name",
               "parts.a b",
               "part name \"a b\" has character 0x20; use letters, digits, '_' and '-'");
  expect_error([] { parse_parts_json(R"({"parts": {}})"); }, "empty_part_set", "parts",
               "the part set has no parts");
  expect_error([] { parse_parts_json(R"({"parts": {"a": [[0,0,0]]}, "extra": 1})"); },
               "unknown_key", "extra", "unknown key \"extra\"; expected \"parts\", \"puzzle\"");
  ParseLimits small;
  small.max_cells = 3;
  expect_error(
      [&] {
        parse_parts_json(R"({"parts": {"a": [[0,0,0],[1,0,0]], "b": [[0,0,0],[1,0,0]]}})", small);
      },
      "too_many_cells", "parts.b", "the parts hold more than 3 cells; the limit is 3");
}

// --- reading a file or standard input ---------------------------------------------------------

// A folder of its own under the system's temporary one, removed at the end.
struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("somaplan-io-test-" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
};

TEST(ReadText, FileBytesAsTheyAre) {
  const TempDir dir;
  const std::string bytes("a\r\n\0b\xff\n", 7);
  const std::string path = (dir.path / "bytes.txt").string();
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(read_text_or_stdin(path), bytes);
  const std::string empty = (dir.path / "empty.txt").string();
  std::ofstream(empty, std::ios::binary).close();
  EXPECT_EQ(read_text_or_stdin(empty), std::string());  // read, not missing
}

TEST(ReadText, DashReadsStandardInput) {
  std::istringstream in("###\n");
  EXPECT_EQ(read_text_or_stdin("-", in), "###\n");
  std::istringstream nothing;
  EXPECT_EQ(read_text_or_stdin("-", nothing), std::string());
}

TEST(ReadText, MissingFileOrDirectoryIsNullopt) {
  const TempDir dir;
  EXPECT_EQ(read_text_or_stdin((dir.path / "absent.txt").string()), std::nullopt);
  EXPECT_EQ(read_text_or_stdin(dir.path.string()), std::nullopt);
  EXPECT_EQ(read_text_or_stdin(""), std::nullopt);
}

TEST(ReadText, OrThrowGivesTheBytesOrAnErrorNamingTheFile) {
  const TempDir dir;
  const std::string path = (dir.path / "plan.json").string();
  std::ofstream(path, std::ios::binary) << "[]";
  EXPECT_EQ(read_text_or_throw(path), "[]");
  const std::string absent = (dir.path / "absent.json").string();
  expect_error([&] { read_text_or_throw(absent, "the plan file"); }, "unreadable", absent,
               "cannot read the plan file");
  const std::string folder = dir.path.string();
  expect_error([&] { read_text_or_throw(folder); }, "unreadable", folder, "cannot read the file");
}

}  // namespace
}  // namespace somaplan
