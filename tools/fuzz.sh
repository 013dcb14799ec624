#!/bin/sh
# Builds the libFuzzer targets of fuzz/ with clang (address + undefined behaviour sanitizers) and
# runs each for FUZZ_SECONDS (default 30). Outside the CMake build on purpose: it needs clang and
# the main build must not depend on it.
#
#   tools/fuzz.sh                 build and run every target
#   FUZZ_SECONDS=300 tools/fuzz.sh json
#   FUZZ_BUILD=/tmp/f tools/fuzz.sh   (default: build-fuzz/ in the repository)
#
# New interesting inputs go to $FUZZ_BUILD/corpus/<target>/ (the kept seeds in fuzz/corpus/ are
# only read); a crash is written to $FUZZ_BUILD/crashes/ and makes the script fail. To keep a
# minimized input: <fuzzer> -minimize_crash=1 <file>, or -merge=1 into fuzz/corpus/<target>/.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
seconds=${FUZZ_SECONDS:-30}
cxx=${CXX_FUZZ:-clang++}
targets=${*:-"shape_text json"}

mkdir -p "$build/crashes"
# The readers and what they use: nothing else of the planner is linked.
sources="geometry/geometry geometry/parts geometry/separation input/io input/library input/library_data"
flags="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I$root/planner/include -I$root/planner/src"
objs=""
for s in $sources; do
  o="$build/$(echo "$s" | tr / _).o"
  if [ ! -f "$o" ] || [ "$root/planner/src/$s.cc" -nt "$o" ] || \
     [ -n "$(find "$root/planner/include/somaplan" "$root/planner/src" -name '*.h' -newer "$o")" ]; then
    # -fsanitize=fuzzer-no-link: instrumented, but main() comes from the fuzzer target's link.
    $cxx $(echo "$flags" | sed 's/fuzzer,/fuzzer-no-link,/') -c "$root/planner/src/$s.cc" -o "$o"
  fi
  objs="$objs $o"
done

status=0
for t in $targets; do
  bin="$build/${t}_fuzzer"
  $cxx $flags "$root/fuzz/${t}_fuzzer.cc" $objs -o "$bin"
  mkdir -p "$build/corpus/$t"
  echo "== $t: ${seconds}s"
  if ! "$bin" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=8192 \
      -print_final_stats=1 -artifact_prefix="$build/crashes/${t}-" \
      "$build/corpus/$t" "$root/fuzz/corpus/$t" 2>&1 | \
      grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|ERROR|SUMMARY|Test unit written"; then
    :
  fi
  if ls "$build/crashes/${t}-"* >/dev/null 2>&1; then
    echo "$t: crash inputs in $build/crashes/" >&2
    status=1
  fi
done
exit $status
