#!/usr/bin/env bash
# Benchmark of fa-server's transport (issue 16), old and new side by side in one run. A benchmark, not a test:
# it prints figures and exits 0 unless something broke (a server that does not start, wrk missing).
#
# For each server binary given (the same flags, weights, maps and requests for both):
#   1. normal: 8 keep-alive clients (wrk -t2 -c8), each POSTing examples/requests/plan_house.json at 364
#      expansions with the full tree every NORMAL_DELAY_MS (20) ms: plan latency p50/p99;
#   2. slow: the same 8 clients while SLOW_TRICKLE (500) connections trickle a request a byte a second and
#      SLOW_IDLE (1000) keep-alive connections sit idle after one request (tests/load/slow_clients.py): their
#      p50/p99 against (1), timeouts, and 5xx other than 503 + Retry-After;
#   3. saturation: plans/s at 100 expansions, tree none, wrk -t2 -c8 without pauses;
#   4. full tree: p50/p99 at 364 expansions, tree full, one connection (wrk -t1 -c1).
# Each phase runs BENCH_SECONDS (20). wrk, the slow clients and the server share the machine's cores.
#
#   tests/load/transport_bench.sh --new build/server/fa-server --old /tmp/fa-old/build/server/fa-server
#   BENCH_SECONDS=3 SLOW_TRICKLE=50 SLOW_IDLE=100 tests/load/transport_bench.sh     # CI's short run (new only)
# Writes the table and every wrk output to $OUT (default <build>/transport-bench).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${FA_BUILD_DIR:-$ROOT/build}
SECS=${BENCH_SECONDS:-20}
TRICKLE=${SLOW_TRICKLE:-500}
IDLE=${SLOW_IDLE:-1000}
DELAY=${NORMAL_DELAY_MS:-20}
OUT=${OUT:-$BUILD/transport-bench}
declare -a names=() binaries=()
while [ $# -gt 0 ]; do
  case $1 in
    --new) names+=(new); binaries+=("$2"); shift 2 ;;
    --old) names+=(old); binaries+=("$2"); shift 2 ;;
    *) echo "usage: $0 [--old FA_SERVER] [--new FA_SERVER]"; exit 2 ;;
  esac
done
if [ ${#names[@]} -eq 0 ]; then names=(new); binaries=("$BUILD/server/fa-server"); fi
command -v wrk >/dev/null || { echo "transport_bench: wrk is not installed"; exit 2; }
mkdir -p "$OUT"
work=$(mktemp -d /tmp/fa_transport_bench_XXXXXX)
pid=
slow_pid=
cleanup() {
  [ -n "$slow_pid" ] && kill "$slow_pid" 2>/dev/null || true
  [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null && wait "$pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

python3 - "$ROOT/examples/requests/plan_house.json" "$work" <<'PY'
import json, sys
req = json.load(open(sys.argv[1]))
req["options"] = {"method": "mcts_drl", "expansions": 364, "tree": "full"}
json.dump(req, open(sys.argv[2] + "/full.json", "w"))
req["options"] = {"method": "mcts_drl", "expansions": 100, "tree": "none"}
json.dump(req, open(sys.argv[2] + "/none.json", "w"))
PY

field() { sed -n "s/.*[ ^]$1=\([^ ]*\).*/\1/p" <<<" $2"; }
cpu_ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }  # the server's user + system CPU, clock ticks
# The RESULT line of a wrk run (tests/bench/server_plan.lua), plus the server's CPU time per answered request:
# under a busy machine requests/s follow the CPU share the scheduler gives the server, CPU per request does not.
wrk_run() {  # out body delay_ms wrk-args...
  local out=$1 body=$2 delay=$3 c0 c1 result
  shift 3
  c0=$(cpu_ticks)
  FA_BODY=$body FA_DELAY_MS=$delay wrk --latency --timeout 5s -d "${SECS}s" "$@" \
    -s "$ROOT/tests/bench/server_plan.lua" "http://127.0.0.1:$port" >"$out" 2>&1 || true
  c1=$(cpu_ticks)
  result=$(grep '^RESULT' "$out" | sed 's/^RESULT //' || echo "requests=0 (wrk failed: $(tail -1 "$out"))")
  echo "$result cpu_ms_per_request=$(python3 -c "n = $(field requests "$result" || echo 0) or 1; \
print(f'{($c1 - $c0) * 1000 / $(getconf CLK_TCK) / n:.3f}')")"
}
summary=$OUT/summary.txt
: >"$summary"
for i in "${!names[@]}"; do
  name=${names[$i]}
  bin=${binaries[$i]}
  [ -x "$bin" ] || { echo "transport_bench: no fa-server at $bin"; exit 2; }
  port=$(python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
  "$bin" --host 127.0.0.1 --port "$port" --weights "$ROOT/models/qnet-default.json" --maps "$ROOT/examples/maps" \
    --threads 2 --no-access-log --log-level warn >"$OUT/$name.server.log" 2>&1 &
  pid=$!
  for _ in $(seq 100); do curl -fs "http://127.0.0.1:$port/readyz" >/dev/null 2>&1 && break; sleep 0.1; done
  curl -fs -o /dev/null -H 'Content-Type: application/json' --data @"$work/full.json" "http://127.0.0.1:$port/v1/plan"
  echo "== $name: $bin on port $port"

  normal=$(wrk_run "$OUT/$name.normal.wrk" "$work/full.json" "$DELAY" -t2 -c8)
  echo "   normal:     $normal"

  python3 "$ROOT/tests/load/slow_clients.py" --port "$port" --trickle "$TRICKLE" --idle "$IDLE" \
    --seconds $((SECS + 15)) >"$OUT/$name.slow.txt" 2>&1 &
  slow_pid=$!
  for _ in $(seq 200); do grep -q '^ready' "$OUT/$name.slow.txt" 2>/dev/null && break; sleep 0.1; done
  echo "   slow:       $(grep '^ready' "$OUT/$name.slow.txt" || echo 'slow clients not ready')"
  slow=$(wrk_run "$OUT/$name.slowload.wrk" "$work/full.json" "$DELAY" -t2 -c8)
  echo "   with slow:  $slow"
  kill -TERM "$slow_pid" 2>/dev/null || true
  wait "$slow_pid" 2>/dev/null || true
  slow_pid=
  slow_stats=$(grep '^{' "$OUT/$name.slow.txt" || echo '{}')  # the slow clients' own summary
  echo "   slow clients: $slow_stats"

  saturation=$(wrk_run "$OUT/$name.saturation.wrk" "$work/none.json" 0 -t2 -c8)
  echo "   saturation: $saturation"
  full=$(wrk_run "$OUT/$name.full.wrk" "$work/full.json" 0 -t1 -c1)
  echo "   full tree:  $full"
  kill -TERM "$pid"
  wait "$pid" || true
  pid=

  echo "$name normal $normal" >>"$summary"
  echo "$name slow $slow" >>"$summary"
  echo "$name slow_clients $slow_stats" >>"$summary"
  echo "$name saturation $saturation" >>"$summary"
  echo "$name full $full" >>"$summary"
done

echo
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(free -g | awk '/Mem:/ {print $2}') GiB," \
  "load $(cut -d' ' -f1-3 /proc/loadavg) at the end; $SECS s a phase; $TRICKLE tricklers + $IDLE idle connections"
printf '%-6s | %-34s | %-46s | %-34s | %-22s\n' server "8 clients: p50 / p99 ms (requests)" \
  "with slow ones: p50 / p99 ms (requests, timeouts, bad 5xx)" "saturation plans/s (CPU ms/request)" \
  "full tree p50 / p99 ms"
for name in "${names[@]}"; do
  n=$(grep "^$name normal " "$summary" | cut -d' ' -f3-)
  s=$(grep "^$name slow " "$summary" | cut -d' ' -f3-)
  t=$(grep "^$name saturation " "$summary" | cut -d' ' -f3-)
  f=$(grep "^$name full " "$summary" | cut -d' ' -f3-)
  printf '%-6s | %-34s | %-46s | %-34s | %-22s\n' "$name" \
    "$(field p50_ms "$n") / $(field p99_ms "$n") ($(field requests "$n"))" \
    "$(field p50_ms "$s") / $(field p99_ms "$s") ($(field requests "$s"), $(field timeouts "$s"), $(field bad_5xx "$s"))" \
    "$(field rps "$t") ($(field cpu_ms_per_request "$t"))" "$(field p50_ms "$f") / $(field p99_ms "$f")"
done | tee -a "$summary"
echo "report: $summary"
