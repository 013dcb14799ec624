// Library figures by name for the benchmarks; a missing one is a broken build of the library,
// so it aborts with a message rather than measuring nothing.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "somaplan/input/library.h"

namespace somaplan::bench {

inline const Figure& figure(const char* name) {
  const Figure* f = find_figure(name);
  if (!f) {
    std::fprintf(stderr, "no figure %s in the library\n", name);
    std::abort();
  }
  return *f;
}

inline const PartSet& parts_of(const Figure& f) {
  return find_puzzle(f.puzzle)->parts;
}

}  // namespace somaplan::bench
