#!/usr/bin/env bash
# /healthz latency under load (issue 12 item 6), loopback only.
#
#   bench/healthz_bench.sh [BUILD_DIR] [DURATION_S]      (defaults: build, 10)
#
# Starts the daemon (fresh database, 2 workers, 2 I/O threads), plans the cube, then measures
# /healthz with wrk (1 thread, 1 connection, --latency) three times in the same run:
#   baseline  /healthz alone;
#   flood     while a second wrk (2 threads, 50 connections) re-posts the solved cube
#             (identical POST /v1/jobs: every one answered "existing");
#   bedlam    while two long complete searches keep both workers busy (the row keeps its name).
# Prints each p99 (and p50) and its ratio to the baseline, the flood's requests/s, and PASS/FAIL
# against the target (p99 under 10 ms). Figures vary with the machine's load: quote medians of
# runs, and compare builds by interleaving their runs.
set -euo pipefail

BUILD=${1:-build}
DURATION=${2:-10}
. "$(dirname "$0")/daemon_bench_lib.sh"
bench_setup "$BUILD"
start_daemon --workers 2 --io-threads 2 --grace 0
CUBE='{"figure": "cube"}'
plan_cube

# wrk's latency line for quantile $1 ("99%" unless told) in milliseconds.
quantile_ms() {
  awk -v q="${1:-99%}" '$1 == q {
         v = $2; u = v; sub(/[0-9.]+/, "", u); sub(/[a-z]+$/, "", v);
         f = (u == "us") ? 0.001 : (u == "ms") ? 1 : (u == "s") ? 1000 : (u == "m") ? 60000 : 1;
         printf "%.3f\n", v * f }'
}
healthz() {  # label -> prints p99 ms, keeps wrk's output in $WORK/$label.txt
  wrk -t1 -c1 -d"${DURATION}s" --latency "$BASE/healthz" >"$WORK/$1.txt"
  quantile_ms <"$WORK/$1.txt"
}

BASELINE=$(healthz baseline)
p50() { quantile_ms 50% <"$WORK/$1.txt"; }

cat >"$WORK/post.lua" <<LUA
wrk.method = "POST"
wrk.body = '$CUBE'
wrk.headers["Content-Type"] = "application/json"
LUA
wrk -t2 -c50 -d"$((DURATION + 2))s" -s "$WORK/post.lua" "$BASE/v1/jobs" >"$WORK/flood_wrk.txt" &
FLOOD=$!
sleep 1
FLOODED=$(healthz flood)
wait "$FLOOD" || true
FLOOD=
FLOOD_RPS=$(awk '/Requests\/sec/ {print $2}' "$WORK/flood_wrk.txt")
FLOOD_NON2XX=$(awk '/Non-2xx/ {print $5}' "$WORK/flood_wrk.txt")

# Two jobs of minutes (the 4x4x4 box of 16 L-tetracubes, complete search; tests/server's
# slow_job): Bedlam's complete search, used here before, now ends within the measurement.
slow_job() {
  python3 -c 'import json, sys
cells = [[x, y, z] for x in range(4) for y in range(4) for z in range(4)]
ell = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]
print(json.dumps({"shape": {"cells": cells}, "name": "slow box of ells",
                  "parts": {"parts": {"ell%d" % i: ell for i in range(1, 17)}},
                  "options": {"boredom": False, "best_k": int(sys.argv[1])}}))' "$1"
}
B1=$(post "$(slow_job 16)" | json_field "['id']")
B2=$(post "$(slow_job 15)" | json_field "['id']")
for _ in $(seq 100); do
  [ "$(state_of "$B1")" = running ] && [ "$(state_of "$B2")" = running ] && break
  sleep 0.1
done
BEDLAM=$(healthz bedlam)
STILL="$(state_of "$B1") $(state_of "$B2")"
curl -s -X DELETE "$BASE/v1/jobs/$B1" >/dev/null
curl -s -X DELETE "$BASE/v1/jobs/$B2" >/dev/null

echo
printf "%-44s %10s %10s %10s\n" "/healthz p99 (wrk -t1 -c1 -d${DURATION}s)" "ms" "x baseline" "p50 ms"
for row in "baseline:$BASELINE" "flood:$FLOODED" "bedlam:$BEDLAM"; do
  label=${row%%:*} v=${row#*:}
  case $label in
    baseline) what="alone" ;;
    flood) what="identical-POST flood (wrk -t2 -c50)" ;;
    bedlam) what="two long jobs running ($STILL)" ;;
  esac
  printf "%-44s %10s %10s %10s\n" "$what" "$v" \
    "$(awk -v a="$v" -v b="$BASELINE" 'BEGIN { printf "%.2f", (b > 0) ? a / b : 0 }')" "$(p50 "$label")"
done
echo "flood: ${FLOOD_RPS} POST/s, non-2xx: ${FLOOD_NON2XX:-0}"
verdict=PASS
for v in "$FLOODED" "$BEDLAM"; do
  awk -v a="$v" 'BEGIN { exit !(a < 10) }' || verdict=FAIL
done
echo "target /healthz p99 < 10 ms under both loads: $verdict"
