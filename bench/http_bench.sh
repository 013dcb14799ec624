#!/usr/bin/env bash
# HTTP load figures for somaplan-daemon, loopback only.
#
#   bench/http_bench.sh [BUILD_DIR] [DURATION_S]      (defaults: build, 10)
#
# 1. starts the daemon on 127.0.0.1 (a free port, a fresh database in a temp dir);
# 2. submits the cube and waits for its plan;
# 3. wrk (2 threads, 50 connections, DURATION_S) on a cached plan GET and a job status GET:
#    requests/s and latency percentiles;
# 4. jobs end to end: N distinct planning jobs (the cube with N different robots: each one is
#    planned) submitted at once, timed until all have succeeded; then N moved/turned copies of
#    the cube (answered from the cache at submission), timed the same way.
set -euo pipefail

BUILD=${1:-build}
DURATION=${2:-10}
N=${N:-40}
. "$(dirname "$0")/daemon_bench_lib.sh"
bench_setup "$BUILD"
start_daemon --workers 2
plan_cube
PLAN=$(curl -s "$BASE/v1/jobs/$JOB" | json_field "['plans'][0]")
echo "cube: job $JOB plan $PLAN"

echo
echo "== GET /v1/plans/$PLAN (cached plan), wrk -t2 -c50 -d${DURATION}s"
wrk -t2 -c50 -d"${DURATION}s" --latency "$BASE/v1/plans/$PLAN" | grep -E "Requests/sec|Latency|50%|75%|90%|99%|requests in|Non-2xx"
echo
echo "== GET /v1/jobs/$JOB (job status), wrk -t2 -c50 -d${DURATION}s"
wrk -t2 -c50 -d"${DURATION}s" --latency "$BASE/v1/jobs/$JOB" | grep -E "Requests/sec|Latency|50%|75%|90%|99%|requests in|Non-2xx"

echo
echo "== jobs end to end (N=$N, 2 workers): submitted back to back on one keep-alive"
echo "   connection, then polled until every one has succeeded"
python3 - "$PORT" "$N" <<'PY'
import http.client, json, sys, time
port, n = int(sys.argv[1]), int(sys.argv[2])
conn = http.client.HTTPConnection("127.0.0.1", port)

def call(method, path, body=None):
    headers = {"Content-Type": "application/json"} if body is not None else {}
    conn.request(method, path, json.dumps(body) if body is not None else None, headers)
    r = conn.getresponse()
    return r.status, json.loads(r.read())

cube = [[x, y, z] for z in range(3) for y in range(3) for x in range(3)]
def moved(i):
    q, dx, dy = i % 4, 5 + i, -3 - 2 * i
    out = []
    for x, y, z in cube:
        for _ in range(q):
            x, y = -y, x
        out.append([x + dx, y + dy, z])
    return {"shape": {"cells": out}}

def run(label, bodies):
    t0 = time.time()
    ids = [call("POST", "/v1/jobs", b)[1]["id"] for b in bodies]
    t_submit = time.time() - t0
    pending, states = set(ids), {}
    while pending:
        for i in list(pending):
            st = call("GET", "/v1/jobs/" + i)[1]["state"]
            if st not in ("queued", "running"):
                states[i] = st
                pending.discard(i)
        if pending:
            time.sleep(0.02)
    dt = time.time() - t0
    ok = sum(1 for s in states.values() if s == "succeeded")
    print(f"{label}: {ok}/{n} succeeded in {dt:.2f} s = {n / dt:.1f} jobs/s end to end "
          f"(submission alone {t_submit:.2f} s)")

run("distinct planning jobs (cube, N robots)", [{"figure": "cube", "robot": {"cubit_mm": 30 + 0.25 * i}} for i in range(n)])
run("moved/turned copies (cache answers)", [moved(i) for i in range(n)])
PY
echo
curl -s "$BASE/v1/stats" | python3 -c "import sys, json; s = json.load(sys.stdin); print('stats: plan_seconds', s['plan_seconds'], 'cache', s['cache'], 'planner runs', s['planner']['runs'])"
