// The shipped figure tables as plain data, turned into Figure values by library.cc.
#pragma once

#include <cstdint>
#include <vector>

#include "somaplan/input/library.h"

namespace somaplan::detail {

struct CountData {
  uint64_t value;
  CountKind kind;
  const char* source;
};

struct FigureData {
  const char* name;
  const char* source;
  const char* text;               // layered text, bottom layer first
  std::vector<CountData> counts;  // primary first; empty when no source gives one
};

// Soma figures (puzzle "soma"), sorted by name.
const std::vector<FigureData>& soma_figure_data();

}  // namespace somaplan::detail
