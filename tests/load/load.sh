#!/usr/bin/env bash
# Load test of fa-server on loopback (issue 9):
#  1. saturation: wrk for LOAD_SECONDS (default 60) with LOAD_CONNECTIONS connections (default 16) and the mix
#     of mix.lua (valid plans in free space and on a map, invalid bodies of every 4xx class, oversized bodies);
#  2. soak: the same mix at a steady rate (LOAD_SOAK_RATE requests/s, default 200) for SOAK_SECONDS (default
#     300), sampling the server's resident memory (VmRSS from /proc) every SOAK_SAMPLE_SECONDS (default 5).
# Fails on a crash, on any 5xx other than 503 with Retry-After, on any socket error (connect, read, write) or
# request over wrk's 10 s timeout, in either phase, on a non-zero exit after SIGTERM, and when the
# resident memory of the soak's last quarter exceeds its first sample by more than LOAD_RSS_GROWTH_MB (16)
# and 15%. Prints p50/p99 of each phase and the RSS curve; writes them to $OUT (default build/load-report).
#   tests/load/load.sh
#   LOAD_SECONDS=10 SOAK_SECONDS=30 tests/load/load.sh
# Env: FA_SERVER (default <build>/server/fa-server), FA_BUILD_DIR (default <repo>/build), LOAD_THREADS (2).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${FA_BUILD_DIR:-$ROOT/build}
SERVER=${FA_SERVER:-$BUILD/server/fa-server}
LOAD_SECONDS=${LOAD_SECONDS:-60}
SOAK_SECONDS=${SOAK_SECONDS:-300}
SAMPLE=${SOAK_SAMPLE_SECONDS:-5}
CONNS=${LOAD_CONNECTIONS:-16}
THREADS=${LOAD_THREADS:-2}
RATE=${LOAD_SOAK_RATE:-200}
SOAK_CONNS=4
GROWTH_MB=${LOAD_RSS_GROWTH_MB:-16}
OUT=${OUT:-$BUILD/load-report}
MAX_BODY_KB=64

command -v wrk >/dev/null || { echo "load.sh: wrk is not installed (apt-get install wrk)"; exit 2; }
[ -x "$SERVER" ] || { echo "load.sh: no fa-server at $SERVER (build it, or set FA_SERVER)"; exit 2; }
mkdir -p "$OUT"
work=$(mktemp -d /tmp/fa_load_XXXXXX)
server_pid=
cleanup() {
  [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null && kill -TERM "$server_pid" && wait "$server_pid" || true
  rm -rf "$work"
}
trap cleanup EXIT

weights=$ROOT/models/qnet-default.json
if [ ! -f "$weights" ]; then
  weights=$work/weights.json
  python3 -c "import sys; sys.path.insert(0, '$ROOT/tests/faults'); import json, fa_harness; \
print(json.dumps(fa_harness.small_weights()))" >"$weights"
fi
"$SERVER" --host 127.0.0.1 --port 0 --weights "$weights" --maps "$ROOT/examples/maps" --threads 2 \
  --max-body-kb "$MAX_BODY_KB" --no-access-log >"$OUT/server.log" 2>&1 &
server_pid=$!
port=
for _ in $(seq 1 300); do
  port=$(grep -o 'listening on http://[^:]*:[0-9]*' "$OUT/server.log" | grep -o '[0-9]*$' || true)
  [ -n "$port" ] && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$OUT/server.log"; echo "load.sh: fa-server died at start"; exit 1; }
  sleep 0.1
done
[ -n "$port" ] || { echo "load.sh: fa-server never listened"; exit 1; }
url=http://127.0.0.1:$port
echo "fa-server pid $server_pid on $url (weights $weights)"
# Warm the map cache so the soak's first RSS sample already holds the map.
curl -sf -o /dev/null -X POST -H 'Content-Type: application/json' "$url/v1/plan" \
  -d '{"robot":{"x":-2,"y":-0.5,"theta":0},"human":{"history":[{"t":0,"x":-0.5,"y":-0.5},{"t":0.5,"x":-0.2,"y":-0.5}]},"map":{"id":"turtlebot3_world"}}'

rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$server_pid/status"; }
check_alive() {
  kill -0 "$server_pid" 2>/dev/null || { tail -30 "$OUT/server.log"; echo "load.sh: fa-server crashed ($1)"; exit 1; }
}
failed=0
# Runs wrk with mix.lua; its RESULT line goes to $OUT/<name>.wrk.txt. Returns wrk's exit code. May run in the
# background: it sets no variable, the verdict is judge's, in this shell.
run_wrk() {  # name conns duration delay_ms
  local name=$1 conns=$2 dur=$3 delay=$4
  LOAD_BIG_KB=$((MAX_BODY_KB + 16)) LOAD_DELAY_MS=$delay \
    wrk -t"$THREADS" -c"$conns" -d"${dur}s" --timeout 10s --latency -s "$ROOT/tests/load/mix.lua" "$url" \
    >"$OUT/$name.wrk.txt" 2>&1
}
# The verdict on one phase: a 5xx other than 503 + Retry-After, a socket error (connect, read, write) or a
# request over wrk's 10 s timeout fails the run.
judge() {  # name
  local name=$1 result
  result=$(grep '^RESULT' "$OUT/$name.wrk.txt" | sed 's/^RESULT //' || true)
  if [ -z "$result" ]; then cat "$OUT/$name.wrk.txt"; echo "load.sh: $name: wrk printed no RESULT"; return 1; fi
  echo "$name: $result"
  echo "$name: $result" >>"$OUT/summary.txt"
  local verdict=0 field value
  for field in bad_5xx socket_errors timeouts; do
    value=$(sed -n "s/.*[ ^]$field=\([0-9]*\).*/\1/p" <<<" $result")
    if [ "${value:-1}" != 0 ]; then
      echo "load.sh: FAIL: $name had $field=${value:-missing}"
      verdict=1
    fi
  done
  return $verdict
}

: >"$OUT/summary.txt"
t0=$(date +%s)
echo "saturation: ${LOAD_SECONDS} s, $CONNS connections"
run_wrk saturation "$CONNS" "$LOAD_SECONDS" 0 || { cat "$OUT/saturation.wrk.txt"; echo "load.sh: wrk failed"; exit 1; }
check_alive saturation
judge saturation || failed=1
rss_after_load=$(rss_kb)
echo "rss after saturation: $rss_after_load kB"

# Soak: SOAK_CONNS connections, each pausing so that together they send about RATE requests/s.
delay=$(( SOAK_CONNS * 1000 / RATE ))
echo "soak: ${SOAK_SECONDS} s at about $RATE requests/s ($SOAK_CONNS connections, ${delay} ms between requests)"
csv=$OUT/soak_rss.csv
echo "seconds,rss_kb" >"$csv"
run_wrk soak "$SOAK_CONNS" "$SOAK_SECONDS" "$delay" &
wrk_pid=$!
start=$(date +%s)
while kill -0 "$wrk_pid" 2>/dev/null; do
  check_alive soak
  echo "$(( $(date +%s) - start )),$(rss_kb)" >>"$csv"
  sleep "$SAMPLE"
done
wait "$wrk_pid" || { cat "$OUT/soak.wrk.txt"; echo "load.sh: wrk failed in the soak"; failed=1; }
check_alive "after soak"
judge soak || failed=1
echo "$(( $(date +%s) - start )),$(rss_kb)" >>"$csv"

# Memory verdict: the mean of the last quarter of samples against the first sample.
read -r first last_q peak n < <(awk -F, 'NR > 1 { v[++n] = $2; if ($2 > m) m = $2 }
  END { q = int(n * 3 / 4) + 1; s = 0; c = 0; for (i = q; i <= n; i++) { s += v[i]; c++ }
        printf "%d %d %d %d\n", v[1], s / c, m, n }' "$csv")
growth=$(( last_q - first ))
echo "soak rss: first $first kB, last-quarter mean $last_q kB, peak $peak kB, $n samples (curve in $csv)"
awk -F, 'NR > 1 { printf "%s%ss:%dMB", (NR > 2 ? " " : ""), $1, $2 / 1024 } END { print "" }' "$csv"
echo "soak rss: first=${first}kB last_quarter_mean=${last_q}kB peak=${peak}kB samples=$n" >>"$OUT/summary.txt"
if [ "$growth" -gt $(( GROWTH_MB * 1024 )) ] && [ "$growth" -gt $(( first * 15 / 100 )) ]; then
  echo "load.sh: resident memory grew by $growth kB during the soak"
  failed=1
fi

kill -TERM "$server_pid"
set +e
wait "$server_pid"
rc=$?
set -e
server_pid=
if [ $rc -ne 0 ]; then echo "load.sh: fa-server exited with $rc after SIGTERM"; tail -20 "$OUT/server.log"; failed=1; fi
echo "total: $(( $(date +%s) - t0 )) s; report in $OUT"
exit $failed
