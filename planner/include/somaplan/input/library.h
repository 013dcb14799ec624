// The shipped library: puzzles (part sets) and figures (targets) with their published numbers of
// solutions. The data is compiled into the program (library_data.cc, layered text parsed on
// first use), so it does not depend on the working directory.
//
// The tables are immutable after their first construction (thread-safe static initialisation);
// every accessor returns a reference into them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "somaplan/geometry/parts.h"

namespace somaplan {

struct Puzzle {
  std::string name;         // lower case, unique: "soma", "bedlam", ...
  std::string description;  // one line
  std::string source;       // where the part set is described
  PartSet parts;
};

// What a published count counts.
enum class CountKind {
  fixed,                // fixed-position solutions (no symmetry identified)
  rotation,             // classes under the figure's proper rotations
  rotation_reflection,  // classes under rotations and reflections (mirror parts swapped)
};

const char* to_string(CountKind kind);  // "fixed", "rotation", "rotation_reflection"

// One published count and who published it.
struct PublishedCount {
  uint64_t value = 0;
  CountKind kind = CountKind::fixed;
  std::string source;
};

struct Figure {
  std::string name;    // lower case, unique across figures
  std::string puzzle;  // the Puzzle::name whose parts build it
  std::string source;  // where the shape comes from
  Shape shape;         // lowest layer at z = 0, normalized
  // The primary published count. published_count == 0 with has_published_count == false means
  // unknown; a figure with no solution has has_published_count == true and 0.
  uint64_t published_count = 0;
  CountKind count_kind = CountKind::fixed;
  bool has_published_count = false;
  std::vector<PublishedCount> counts;  // every count found, the primary one first
};

const std::vector<Puzzle>& puzzles();
const std::vector<Figure>& figures();

// Case-insensitive lookups; nullptr when there is no such entry.
const Puzzle* find_puzzle(std::string_view name);
const Figure* find_figure(std::string_view name);

}  // namespace somaplan
