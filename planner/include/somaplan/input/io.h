// Reading and writing shapes and part sets: the layered text format and JSON
// (docs/input-formats.md is the reference, with every error code).
//
// Contract: every parser either returns a value or throws InputError(code, where, message);
// where is "line L, column C" (1-based, columns in bytes) for text and a JSON path such as
// "cells[3][1]" or "parts.ell[2]" for JSON. Sizes are bounded before anything is allocated in
// proportion to them: a text longer than max_bytes is refused unread, a cell count above
// max_cells is refused before the cells are stored, a coordinate beyond kMaxCoordinate is
// refused where it is read. No parser recurses on its input or allocates a grid.
//
// Parsed shapes keep the coordinates the input gives (sorted, not normalized: a plan speaks the
// user's frame). Parsed parts are normalized and checked face-connected. Neither is checked
// against the other: that is validate() (parts.h).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "somaplan/geometry/parts.h"

namespace somaplan {

// The longest text or JSON document a parser reads (256 KiB).
inline constexpr size_t kMaxInputBytes = 256 * 1024;

struct ParseLimits {
  int max_cells = kDefaultMaxCells;  // cells of a shape, or of all parts of a set together
  size_t max_bytes = kMaxInputBytes;
};

// --- Layered text -----------------------------------------------------------------------------
// One block of rows per layer, bottom layer (z = 0) first, blocks separated by blank lines. In a
// block the first row is the far side (y highest), like a map seen from above; x grows to the
// right. '#', a letter or a digit is a cubie, '.' is empty; spaces and tabs between characters
// are ignored. Lines starting with "//" or ";" are comments. Every row of every layer must have
// the same number of cells and every layer the same number of rows; a layer with no cubie is
// refused (it would leave the layers above floating).
Shape parse_shape_text(std::string_view text, std::string name = "", const ParseLimits& = {});

// A text whose letters (or digits) name parts, e.g. a solution or a part set drawn in place; '#'
// is refused because it names no part. Case matters: 'a' and 'A' are two parts. Cells stay in
// the text's coordinates.
struct LetteredShape {
  Shape shape;
  std::map<char, Cells> parts;
};
LetteredShape parse_lettered_text(std::string_view text, const ParseLimits& = {});

// A part set drawn as lettered text: one part per character, named by it, normalized, each
// checked face-connected.
PartSet parse_parts_text(std::string_view text, const ParseLimits& = {});

// The inverse of parse_shape_text for its bounding box: parse_shape_text(format_shape_text(c))
// gives normalize(c) whenever no layer of the box is empty. Rows end with '\n'.
std::string format_shape_text(const Cells& cells);

// Lettered text of parts drawn in place (e.g. a solution), '.' where no part is.
std::string format_lettered_text(const std::map<char, Cells>& parts);

// --- JSON -------------------------------------------------------------------------------------
// A shape: {"cells": [[x,y,z], ...], "name": "..."} (name optional; it wins over the argument)
// or the bare array [[x,y,z], ...]. Unknown keys are refused.
Shape parse_shape_json(std::string_view text, std::string name = "", const ParseLimits& = {});

// JSON when the first non-blank character is '{' or '[', else layered text.
Shape parse_shape(std::string_view text, std::string name = "", const ParseLimits& = {});

// A part set, in any of these forms:
//   {"parts": {"vee": [[0,0,0], ...], ...}}            object of name -> cells (order kept)
//   {"parts": [{"name": "vee", "cells": [...]}, ...]}   or a list of named parts
//   [{"name": "vee", "cells": [...]}, ...]               the bare list
//   "soma"  or  {"puzzle": "soma"}                       a shipped puzzle by name (library.h)
// Parts are normalized; names must be unique and non-empty; each part is face-connected.
PartSet parse_parts_json(std::string_view text, const ParseLimits& = {});

// [[x,y,z], ...] in the given order.
nlohmann::json cells_to_json(const Cells& cells);
nlohmann::json shape_to_json(const Shape& shape);    // {"name":..., "cells": [...]}
nlohmann::json parts_to_json(const PartSet& parts);  // [{"name":..., "cells": [...]}, ...]

// Reads [[x,y,z], ...] at path where (order kept, duplicates refused): a non-array, a cell that
// is not an array of three, a non-integer or a coordinate beyond kMaxCoordinate, more than
// max_cells cells, an empty list: each is an InputError naming the element.
Cells cells_from_json(const nlohmann::json& j, const std::string& where,
                      int max_cells = kDefaultMaxCells);
Cells cells_from_json(const nlohmann::ordered_json& j, const std::string& where,
                      int max_cells = kDefaultMaxCells);

// Parses JSON text with the size limit, turning a syntax error's byte offset into
// "line L, column C". Shared by every JSON reader of user input.
nlohmann::ordered_json parse_json_text(std::string_view text, size_t max_bytes = kMaxInputBytes);

}  // namespace somaplan
