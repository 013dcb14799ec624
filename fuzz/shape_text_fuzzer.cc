// libFuzzer target: the layered text readers. Any input must either parse or throw InputError
// (never crash, hang or allocate beyond the limits); what parses must survive the writer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"

using namespace somaplan;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Shape s = parse_shape_text(text);
    // Round trip: the writer draws the normalized cells back.
    const Cells back = parse_shape_text(format_shape_text(s.cells)).cells;
    if (back != normalize(s.cells)) __builtin_trap();
  } catch (const InputError&) {
  }
  try {
    const LetteredShape l = parse_lettered_text(text);
    if (parse_lettered_text(format_lettered_text(l.parts)).shape.cells != normalize(l.shape.cells))
      __builtin_trap();
  } catch (const InputError&) {
  }
  try {
    for (const Part& p : parse_parts_text(text))
      if (!face_connected(p.cells) || p.cells != normalize(p.cells)) __builtin_trap();
  } catch (const InputError&) {
  }
  return 0;
}
