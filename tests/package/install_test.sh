#!/usr/bin/env bash
# `cmake --install` into a fresh prefix, then use what it installed as a user would:
# - the four binaries answer --version with project(VERSION);
# - the systemd unit: DynamicUser, StateDirectory=somaplan, a stop timeout above the daemon's
#   drain grace (its default and the example config's), and `systemd-analyze verify` passes;
# - the installed daemon, started with the installed config, serves /readyz and, when this
#   build made the page, the dashboard from share/somaplan/dashboard (its default there);
# - a tiny project configured against the prefix finds the library (find_package(somaplan))
#   and counts the cube's 11520 solutions with it.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
version=$(sed -n 's/^project(somaplan VERSION \([0-9.]*\).*/\1/p' "$source/CMakeLists.txt")

for bin in somaplan somaplan-daemon somaplan-client adept-sim; do
  [ -x "$prefix/bin/$bin" ] || fail "bin/$bin not installed"
  out=$("$prefix/bin/$bin" --version)
  [[ "$out" == "$bin $version"* ]] || fail "$bin --version says '$out', not '$bin $version ...'"
  echo "ok: $out"
done
for f in share/doc/somaplan/README.md share/doc/somaplan/docs/api.md \
         share/doc/somaplan/examples/somaplan.json etc/somaplan/somaplan.json \
         lib/systemd/system/somaplan.service lib/cmake/somaplan/somaplanConfig.cmake \
         lib/libsomaplan_planner.a include/somaplan/solve/solver.h; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done

unit=$prefix/lib/systemd/system/somaplan.service
grep -qx 'DynamicUser=yes' "$unit" || fail "the unit lacks DynamicUser=yes"
grep -qx 'StateDirectory=somaplan' "$unit" || fail "the unit lacks StateDirectory=somaplan"
grep -qx "ExecStart=$prefix/bin/somaplan-daemon --config $prefix/etc/somaplan/somaplan.json" "$unit" \
  || fail "the unit's ExecStart is not the installed daemon with the installed config: $(grep ExecStart "$unit")"
stop=$(sed -n 's/^TimeoutStopSec=//p' "$unit")
default_grace=$("$prefix/bin/somaplan-daemon" --help | sed -n 's/.*--grace.*(default \([0-9]*\)).*/\1/p')
config_grace=$(sed -n 's/.*"grace": *\([0-9]*\).*/\1/p' "$prefix/etc/somaplan/somaplan.json")
[ -n "$default_grace" ] && [ -n "$config_grace" ] || fail "cannot read the grace (help, config)"
[ "$stop" -gt "$default_grace" ] && [ "$stop" -gt "$config_grace" ] \
  || fail "TimeoutStopSec=$stop does not exceed the grace ($default_grace default, $config_grace config)"
echo "ok: TimeoutStopSec=$stop > grace $default_grace s"
if command -v systemd-analyze >/dev/null; then
  SYSTEMD_LOG_LEVEL=err systemd-analyze verify "$unit" || fail "systemd-analyze verify $unit"
  echo "ok: systemd-analyze verify"
fi

# The installed daemon with the installed config (on a free port, its own state folder). A
# build without the page gets a stand-in, so that the default folder is checked either way.
page=$prefix/share/somaplan/dashboard/index.html
if [ ! -f "$page" ]; then
  echo "note: this build made no dashboard (SOMAPLAN_BUILD_DASHBOARD=OFF); a stand-in page"
  mkdir -p "$(dirname "$page")" && echo "<title>stand-in $$</title>" >"$page"
fi
"$prefix/bin/somaplan-daemon" --config "$prefix/etc/somaplan/somaplan.json" --port 0 \
  --port-file "$work/port" --data-dir "$work/state" --log-level warn >"$work/daemon.log" 2>&1 &
daemon=$!
trap 'kill $daemon 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -s "$work/port" ] && break; sleep 0.05; done
port=$(cat "$work/port")
curl -fs "http://127.0.0.1:$port/readyz" >/dev/null || fail "the installed daemon is not ready"
curl -fs "http://127.0.0.1:$port/" | cmp -s - "$page" || fail "/ is not the page in share/somaplan/dashboard"
echo "ok: the installed daemon serves share/somaplan/dashboard at / by default"
kill -TERM $daemon && wait $daemon || fail "the daemon did not stop cleanly on SIGTERM"
trap - EXIT

# Another project against the install tree.
cmake -S "$source/tests/package/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/consumer.log" \
  || { cat "$work/consumer.log"; fail "find_package(somaplan) against the install tree"; }
cmake --build "$work/consumer" >>"$work/consumer.log" || { cat "$work/consumer.log"; fail "consumer build"; }
count=$("$work/consumer/count_cube")
[ "$count" = 11520 ] || fail "the consumer counts $count cube solutions, not 11520"
echo "ok: find_package(somaplan) consumer counts $count"
