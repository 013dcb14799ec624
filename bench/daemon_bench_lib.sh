# Shared by bench/http_bench.sh and bench/healthz_bench.sh (sourced, not run): the daemon on a
# free loopback port with a fresh database in a temp dir, wrk checked, and the curl helpers both
# scripts use.
#
#   bench_setup BUILD      checks BUILD/bin/somaplan-daemon and wrk, makes $WORK, sets the exit
#                          trap (stops $FLOOD if set, then the daemon; removes $WORK)
#   start_daemon ARGS...   somaplan-daemon --port 0 --data-dir $WORK/data ARGS; sets PID, PORT, BASE
#   json_field EXPR        reads JSON on stdin, prints json.load(stdin)EXPR
#   post BODY              POST /v1/jobs with a JSON body, prints the answer
#   state_of ID            the job's state
#   wait_done ID           polls until the job leaves queued/running; prints its state
#                          ("timeout" after 30 s)
#   plan_cube              submits {"figure": "cube"} and waits; sets JOB; exits 1 unless it
#                          succeeded

bench_setup() {
  DAEMON="$1/bin/somaplan-daemon"
  [ -x "$DAEMON" ] || { echo "no $DAEMON: build the somaplan-daemon target first" >&2; exit 2; }
  command -v wrk >/dev/null || { echo "wrk is not installed" >&2; exit 2; }
  WORK=$(mktemp -d)
  trap bench_cleanup EXIT
}

bench_cleanup() {
  [ -n "${FLOOD:-}" ] && kill "$FLOOD" 2>/dev/null || true
  [ -n "${PID:-}" ] && kill -TERM "$PID" 2>/dev/null && wait "$PID" 2>/dev/null || true
  rm -rf "$WORK"
}

start_daemon() {
  "$DAEMON" --port 0 --port-file "$WORK/port" --data-dir "$WORK/data" --log-level warn \
    --max-queued 100000 "$@" >"$WORK/daemon.log" 2>&1 &
  PID=$!
  for _ in $(seq 100); do [ -s "$WORK/port" ] && break; sleep 0.1; done
  [ -s "$WORK/port" ] || { echo "the daemon did not start:" >&2; cat "$WORK/daemon.log" >&2; exit 1; }
  PORT=$(cat "$WORK/port")
  BASE="http://127.0.0.1:$PORT"
  echo "daemon pid $PID on $BASE"
}

json_field() { python3 -c "import sys, json; print(json.load(sys.stdin)$1)"; }
post() { curl -s -X POST "$BASE/v1/jobs" -H 'Content-Type: application/json' -d "$1"; }
state_of() { curl -s "$BASE/v1/jobs/$1" | json_field "['state']"; }

wait_done() {
  local state
  for _ in $(seq 600); do
    state=$(state_of "$1")
    case "$state" in queued|running) sleep 0.05 ;; *) echo "$state"; return ;; esac
  done
  echo timeout
}

plan_cube() {
  JOB=$(post '{"figure": "cube"}' | json_field "['id']")
  local state
  state=$(wait_done "$JOB")
  [ "$state" = succeeded ] || { echo "cube job ended $state" >&2; exit 1; }
}
