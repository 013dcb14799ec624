#!/usr/bin/env bash
# The test command: installs what is missing, builds once (warnings are errors), runs every test
# in parallel; then the store, engine, server and end-to-end suites again under the sanitizer
# presets named by SOMAPLAN_SANITIZERS, in trees that build only those suites (CMakePresets.json).
# Default "asan tsan" (ASan+UBSan, then ThreadSanitizer: about 12 and 7 minutes cold on two cores);
# "asan" alone skips the slower TSan; "0" skips both (the quick loop: `ctest --test-dir build -LE slow`).
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
bash tools/build.sh -DCMAKE_COMPILE_WARNING_AS_ERROR=ON
# Include the long counts (the Bedlam cube's 19186 classes, about a minute on both cores).
export SOMAPLAN_SLOW_TESTS=1
ctest --test-dir build -j"$(nproc)" --output-on-failure --timeout 900
echo "test.sh: build and tests in $(( $(date +%s) - t0 )) s"
sanitizers=${SOMAPLAN_SANITIZERS:-asan tsan}
if [ "$sanitizers" != 0 ]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  for preset in $sanitizers; do
    t1=$(date +%s)
    cmake --preset "$preset" "${launcher[@]}" >/dev/null
    cmake --build --preset "$preset" -j"$(nproc)"
    # The quick suites only: the long counts and the slow searches ran above, unsanitized.
    env -u SOMAPLAN_SLOW_TESTS ctest --preset "$preset" -j"$(nproc)"
    echo "test.sh: $preset in $(( $(date +%s) - t1 )) s"
  done
fi
echo "test.sh: all in $(( $(date +%s) - t0 )) s"
