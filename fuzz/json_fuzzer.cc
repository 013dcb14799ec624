// libFuzzer target: the JSON readers of shapes and part sets (and parse_shape's format
// detection). Any input must either parse or throw InputError; what parses must survive the
// writers.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "somaplan/core/errors.h"
#include "somaplan/input/io.h"

using namespace somaplan;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Shape s = parse_shape_json(text);
    if (parse_shape_json(shape_to_json(s).dump()).cells != s.cells) __builtin_trap();
  } catch (const InputError&) {
  }
  try {
    const PartSet set = parse_parts_json(text);
    const PartSet again = parse_parts_json(parts_to_json(set).dump());
    if (again.size() != set.size()) __builtin_trap();
    for (size_t i = 0; i < set.size(); ++i)
      if (again[i].name != set[i].name || again[i].cells != set[i].cells) __builtin_trap();
  } catch (const InputError&) {
  }
  try {
    parse_shape(text);
  } catch (const InputError&) {
  }
  return 0;
}
