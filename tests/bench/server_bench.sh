#!/usr/bin/env bash
# End-to-end benchmark of fa-server over loopback with keep-alive (wrk):
#   1. latency p50/p99 of POST /v1/plan at 364 expansions with tree=full, one connection (no queueing);
#   2. plans/s at 100 expansions with tree=none, 8 connections on 2 wrk threads;
#   3. the default method (lead) with tree=path, on 1 and on 8 connections, and lead as it was before stop 19
#      (lead_eq1) on 1.
# 1 and 2 pin the paper's method (mcts_drl) so their figures compare with the earlier runs.
# It also reads the server's plan-time histogram from /metrics and the server process's CPU time before and
# after each run: the server's own overhead (HTTP + parse + validation + serialisation, kernel socket work
# included) = its CPU time per request - the mean plan time. Server-Timing splits the handler's part of it.
# Usage: tests/bench/server_bench.sh [build-dir] [seconds]   (needs wrk, curl, python3)
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$src/build}
secs=${2:-10}
port=${FA_BENCH_PORT:-18711}
tmp=$(mktemp -d)
trap 'kill $pid 2> /dev/null || true; wait $pid 2> /dev/null || true; rm -rf "$tmp"' EXIT

weights=${FA_WEIGHTS:-$src/models/qnet-default.json}
if [ ! -f "$weights" ]; then
  echo "no $weights: using random 64-64 weights of the same shape" >&2
  python3 - "$tmp/w.json" << 'PY'
import json, random, sys
random.seed(1)
def layer(o, i, a): return {"weight": [[random.gauss(0, 0.3) for _ in range(i)] for _ in range(o)],
                            "bias": [random.gauss(0, 0.3) for _ in range(o)], "activation": a}
json.dump({"version": 1, "observation": "robot_frame_pose_sincos", "input_mean": [0] * 4, "input_scale": [1] * 4,
           "action_turns": [-0.7853981633974483, 0, 0.7853981633974483], "step_length": 0.3, "time_step": 0.5,
           "layers": [layer(64, 4, "tanh"), layer(64, 64, "tanh"), layer(3, 64, "identity")]}, open(sys.argv[1], "w"))
PY
  weights=$tmp/w.json
fi

"$build/server/fa-server" --port "$port" --weights "$weights" --maps "$src/examples/maps" --no-access-log \
  --log-level warn --queue 64 &
pid=$!
for _ in $(seq 100); do curl -fs "http://127.0.0.1:$port/readyz" > /dev/null && break; sleep 0.1; done

python3 - "$src/examples/requests/plan_house.json" "$tmp" << 'PY'
import json, sys
req = json.load(open(sys.argv[1]))
req["options"] = {"method": "mcts_drl", "expansions": 364, "tree": "full"}
json.dump(req, open(sys.argv[2] + "/full.json", "w"))
req["options"] = {"method": "mcts_drl", "expansions": 100, "tree": "none"}
json.dump(req, open(sys.argv[2] + "/none.json", "w"))
req["options"] = {"tree": "path"}
json.dump(req, open(sys.argv[2] + "/lead.json", "w"))
# The default before stop 19 (the report's lead_eq1), to compare in the same run.
req["options"] = {"tree": "path", "keep_pace": False, "person_spread": 0, "person_spread_rate": 0, "reward_floor": -1}
json.dump(req, open(sys.argv[2] + "/lead_eq1.json", "w"))
PY

plan_stats() {  # "<count> <sum seconds>" of followahead_plan_duration_seconds
  curl -fs "http://127.0.0.1:$port/metrics" |
    awk '/^followahead_plan_duration_seconds_count/ {c=$2} /^followahead_plan_duration_seconds_sum/ {s=$2} END {print c, s}'
}
cpu_ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }  # the server's user + system CPU, clock ticks
run() {  # name body wrk-args...
  local name=$1 body=$2; shift 2
  curl -fs -H 'Content-Type: application/json' --data @"$body" "http://127.0.0.1:$port/v1/plan" > "$tmp/$name.out"
  echo "== $name: answer $(wc -c < "$tmp/$name.out") bytes"
  read -r c0 s0 <<< "$(plan_stats)"
  local t0
  t0=$(cpu_ticks)
  FA_BODY=$body wrk --latency -d "${secs}s" "$@" -s "$src/tests/bench/server_plan.lua" "http://127.0.0.1:$port" |
    tee "$tmp/$name.wrk" | grep -E 'Latency|50%|99%|Requests/sec|Non-2xx|requests in'
  local t1
  t1=$(cpu_ticks)
  read -r c1 s1 <<< "$(plan_stats)"
  # The server's own overhead, HTTP included: its CPU time per request (kernel socket work too) minus the
  # plan time; the wrk client's own work is not in it.
  python3 -c "
c = $c1 - $c0; plan = 1e3 * ($s1 - $s0) / max(c, 1); cpu = 1e3 * ($t1 - $t0) / $(getconf CLK_TCK) / max(c, 1)
print(f'   plans {c}, mean plan time {plan:.3f} ms; server CPU {cpu:.3f} ms per request: '
      f'overhead {cpu - plan:.3f} ms = {100 * (cpu - plan) / plan:.0f}% of the plan')"
}
timing() {  # name body: medians of the Server-Timing phases over 300 sequential keep-alive requests
  python3 - "$port" "$2" "$1" << 'PY'
import http.client, json, statistics, sys, time
port, body, name = int(sys.argv[1]), open(sys.argv[2]).read(), sys.argv[3]
conn = http.client.HTTPConnection("127.0.0.1", port)
phases, totals = {}, []
for _ in range(300):
    t0 = time.perf_counter()
    conn.request("POST", "/v1/plan", body, {"Content-Type": "application/json"})
    r = conn.getresponse(); r.read()
    totals.append(1e3 * (time.perf_counter() - t0))
    for part in r.getheader("Server-Timing").split(","):
        k, v = part.strip().split(";dur=")
        phases.setdefault(k, []).append(float(v))
med = {k: statistics.median(v) for k, v in phases.items()}
own = med["decode"] + med["write"]
print(f"   {name}: median ms  " + "  ".join(f"{k} {v:.3f}" for k, v in med.items()) +
      f"  | client round trip {statistics.median(totals):.3f}; decode+write = {100 * own / med['plan']:.0f}% of plan")
PY
}
run full "$tmp/full.json" -t1 -c1
run none "$tmp/none.json" -t2 -c8
run lead "$tmp/lead.json" -t1 -c1
run lead8 "$tmp/lead.json" -t2 -c8
run lead_eq1 "$tmp/lead_eq1.json" -t1 -c1
echo "== Server-Timing (python http.client, one keep-alive connection)"
timing full "$tmp/full.json"
timing none "$tmp/none.json"
timing lead "$tmp/lead.json"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
