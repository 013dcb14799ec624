#!/usr/bin/env bash
# clang-tidy (Debian's, .clang-tidy's curated checks) over every C++ source of the libraries,
# the daemon and the clients. One command: configures ./build if it has no
# compile_commands.json (no compile), writes the generated version header, then runs.
# Exit status non-zero on any finding; the findings are in /tmp/somaplan-tidy.log.
# Usage: tools/tidy.sh [files...]   (TIDY_JOBS=N to use other than every core)
set -euo pipefail
cd "$(dirname "$0")/.."
tidy=$(command -v clang-tidy || command -v clang-tidy-14) || { echo "tidy: no clang-tidy"; exit 77; }
if [ ! -f build/compile_commands.json ]; then
  cmake -S . -B build -G Ninja -DSOMAPLAN_BUILD_DASHBOARD=OFF >/dev/null
fi
# Only the header the build writes (somaplan/version.h), not a compile.
cmake --build build --target somaplan_version_header >/dev/null
if [ "$#" -eq 0 ]; then
  set -- $(git ls-files 'planner/*.cc' 'storage/*.cc' 'api/*.cc' 'server/*.cc' 'clients/*.cc')
fi
t0=$(date +%s)
printf '%s\n' "$@" | xargs -P"${TIDY_JOBS:-$(nproc)}" -n4 "$tidy" -p build --quiet 2>&1 \
  | grep -v -e '^[0-9]* warnings generated' -e '^Suppressed' -e 'Use -header-filter' \
           -e 'NOLINT' -e '^$' | tee /tmp/somaplan-tidy.log || true
echo "tidy: $# files in $(( $(date +%s) - t0 )) s"
! grep -q -e 'error:' -e 'warning:' /tmp/somaplan-tidy.log
