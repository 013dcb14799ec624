#!/usr/bin/env bash
# clang-tidy (Debian's, .clang-tidy's curated checks) over every C++ source of the libraries,
# the daemon and the clients, against build/compile_commands.json (tools/build.sh makes it).
# Exit status non-zero on any finding. Usage: tools/tidy.sh [files...]
set -euo pipefail
cd "$(dirname "$0")/.."
tidy=$(command -v clang-tidy || command -v clang-tidy-14) || { echo "tidy: no clang-tidy"; exit 77; }
[ -f build/compile_commands.json ] || { echo "tidy: configure ./build first (tools/build.sh)"; exit 2; }
if [ "$#" -eq 0 ]; then
  set -- $(git ls-files 'planner/*.cc' 'storage/*.cc' 'api/*.cc' 'server/*.cc' 'clients/*.cc')
fi
printf '%s\n' "$@" | xargs -P"$(nproc)" -n4 "$tidy" -p build --quiet 2>&1 \
  | grep -v -e '^[0-9]* warnings generated' -e '^Suppressed' -e 'Use -header-filter' \
           -e 'NOLINT' -e '^$' | tee /tmp/somaplan-tidy.log
! grep -q -e 'error:' -e 'warning:' /tmp/somaplan-tidy.log
