// How much longer the tests wait for work under a slow build. The sanitizer presets set
// SOMAPLAN_TEST_TIME_SCALE (CMakePresets.json): planning the cube under ASan at -O1 takes several
// times its Release time, and a wait sized for Release ("the job succeeds within 30 s") fails for
// that reason alone. Every wait for work to finish scales by it; nothing that asserts a bound on
// speed is weakened in the Release run, where the scale is 1.
#pragma once

#include <cstdlib>

namespace somaplan::testing {

// SOMAPLAN_TEST_TIME_SCALE when it is a number of at least 1, else 1.
inline double time_scale() {
  const char* v = std::getenv("SOMAPLAN_TEST_TIME_SCALE");
  if (v == nullptr) return 1;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  return end != v && s >= 1 ? s : 1;
}

}  // namespace somaplan::testing
