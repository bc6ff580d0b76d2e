#!/usr/bin/env bash
# Builds the fa-server image with podman the way ../shared/notes/containers.md describes (local Debian base image,
# runc, --pull=never, --format docker) and tests it for real: starts it with a port on 127.0.0.1 and the same
# hardening as docker/k8s (read-only root, no capabilities), waits for /readyz and the image's HEALTHCHECK,
# POSTs a real request from examples/requests/ and validates the answer against schemas/plan-response.schema.json,
# checks that PID 1 is fa-server running as a non-root user, runs the image's fa-bridge against it as
# docker/compose.yaml does (host network, UDP in, goals out) and wants a goal ahead of a walking person, sends
# SIGTERM to both and wants exit code 0 within 5 s.
# Removes its container and the dangling build layers. Keeps, as caches for the next run, the base image, the
# package stage (localhost/followahead/fa-build-deps:cache) and the image; --clean removes those too.
# Usage: docker/test-container.sh [--clean]
# Env: FA_IMAGE (default localhost/followahead/fa-server:test), FA_JOBS (compile jobs in the build, default 2),
#      FA_REQUEST (default examples/requests/plan_house.json), CONTAINERS_CONF (default docker/containers.conf).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
export CONTAINERS_CONF=${CONTAINERS_CONF:-$root/docker/containers.conf}
image=${FA_IMAGE:-localhost/followahead/fa-server:test}
deps_cache=localhost/followahead/fa-build-deps:cache
base=docker.io/library/debian:bookworm-slim
request=${FA_REQUEST:-examples/requests/plan_house.json}
clean=0
[ "${1:-}" = --clean ] && clean=1
t0=$(date +%s)
say() { echo "test-container: $*"; }
fail() { echo "test-container: FAIL: $*" >&2; exit 1; }

for tool in podman runc mmdebstrap curl; do
  command -v "$tool" >/dev/null || fail "$tool missing (scripts/install-deps.sh all)"
done
/usr/bin/python3 -c 'import jsonschema' 2>/dev/null || fail "python3-jsonschema missing (scripts/install-deps.sh all)"
[ -f "$request" ] || fail "no request $request"

name=fa-test-$$
work=$(mktemp -d /tmp/fa-test-container.XXXXXX)
cleanup() {
  podman rm -f -t 0 "$name" "$name-bridge" "$name-ros2" >/dev/null 2>&1 || true
  podman image prune -f >/dev/null 2>&1 || true
  if [ $clean = 1 ]; then
    podman rmi -f "$image" "$deps_cache" >/dev/null 2>&1 || true
    podman rmi -f "$base" localhost/debian:bookworm >/dev/null 2>&1 || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

docker/build-base.sh
t_base=$(date +%s)
# Two builds that share one layer cache: the package stage, tagged so that pruning keeps it, then the image.
podman build --pull=never --format docker -f docker/Dockerfile --target deps -t "$deps_cache" . >"$work/build-deps.log" 2>&1 \
  || { tail -50 "$work/build-deps.log"; fail "building the package stage"; }
podman build --pull=never --format docker -f docker/Dockerfile --build-arg JOBS="${FA_JOBS:-2}" -t "$image" . \
  >"$work/build.log" 2>&1 || { tail -80 "$work/build.log"; fail "podman build"; }
grep -E 'stage-runtime:|tests? ran|PASSED|FAILED' "$work/build.log" | sed 's/^/  build: /' || true
t_build=$(date +%s)
size=$(podman image inspect --format '{{.Size}}' "$image")
say "image $image: $((size / 1000000)) MB"

# What the image declares: non-root user, port, volume, health check (kept only with --format docker).
user=$(podman image inspect --format '{{.Config.User}}' "$image")
[ -n "$user" ] && [ "${user%%:*}" != 0 ] && [ "${user%%:*}" != root ] || fail "image user is '$user'"
podman image inspect --format '{{json .Config.ExposedPorts}}' "$image" | grep -q '"8080/tcp"' || fail "no EXPOSE 8080"
podman image inspect --format '{{json .Config.Volumes}}' "$image" | grep -q '"/maps"' || fail "no /maps volume"
podman image inspect --format '{{json .Config.Healthcheck}}' "$image" | grep -q livez || fail "no HEALTHCHECK on /livez"

# A loopback port the kernel just handed out; $1 is STREAM (TCP) or DGRAM (UDP).
freeport() { /usr/bin/python3 -c "import socket; s = socket.socket(socket.AF_INET, socket.SOCK_$1); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])"; }
port=$(freeport STREAM)
# --health-interval disable: podman schedules health checks with systemd timers, and CI machines have no systemd;
# the check itself runs below with podman healthcheck run.
podman run -d --name "$name" -p "127.0.0.1:$port:8080" --read-only --cap-drop ALL \
  --security-opt no-new-privileges --health-interval disable "$image" >/dev/null || fail "podman run"
url=http://127.0.0.1:$port
ready=0
for _ in $(seq 1 100); do
  if curl -fsS -o /dev/null "$url/readyz" 2>/dev/null; then ready=1; break; fi
  [ "$(podman inspect --format '{{.State.Running}}' "$name")" = true ] || break
  sleep 0.1
done
[ $ready = 1 ] || { podman logs "$name" >&2; fail "not ready on $url/readyz"; }
say "ready on $url"
podman healthcheck run "$name" >/dev/null || fail "HEALTHCHECK reports unhealthy"
[ "$(podman inspect --format '{{.State.Health.Status}}' "$name")" = healthy ] || fail "health status not healthy"

# PID 1 of the container is fa-server itself, not a shell, and runs unprivileged.
podman exec "$name" cat /proc/1/cmdline | tr '\0' ' ' | grep -q '^/usr/local/bin/fa-server' || fail "PID 1 is not fa-server"
uid=$(podman exec "$name" awk '/^Uid:/ {print $2}' /proc/1/status)
[ -n "$uid" ] && [ "$uid" != 0 ] || fail "fa-server runs as uid '$uid'"
say "PID 1 is fa-server, uid $uid"

code=$(curl -sS -o "$work/plan.json" -w '%{http_code}' -H 'Content-Type: application/json' \
  --data-binary @"$request" "$url/v1/plan") || fail "POST /v1/plan"
[ "$code" = 200 ] || { cat "$work/plan.json" >&2; fail "POST /v1/plan answered $code"; }
docker/check-json.py schemas/plan-response.schema.json "$work/plan.json" || fail "answer violates plan-response.schema.json"
/usr/bin/python3 - "$work/plan.json" "$request" <<'PY' || fail "answer is not a plan for the request"
import json, sys
answer, request = (json.load(open(p)) for p in sys.argv[1:3])
assert answer["status"] == "ok", answer.get("reason")
assert answer["goal"] is not None and len(answer["path"]) >= 2, "no goal path"
if "map" in request:
    assert answer["map"] is not None and answer["map"]["id"] == request["map"]["id"], answer["map"]
    assert answer["stats"]["map_cache"] in ("hit", "miss"), answer["stats"]
assert answer["stats"]["nodes"] > 1, answer["stats"]
print(f"test-container: plan ok: {answer['stats']['nodes']} nodes, {answer['stats']['plan_ms']:.1f} ms, "
      f"goal ({answer['goal']['x']:.2f}, {answer['goal']['y']:.2f})")
PY

# The image's default is method lead with its own bundled net (FA_LEAD_WEIGHTS), and the paper's net beside it.
curl -fsS -o "$work/info.json" "$url/v1/info" || fail "GET /v1/info"
/usr/bin/python3 - "$work/info.json" <<'PY' || fail "/v1/info: lead or its weights missing"
import json, sys
info = json.load(open(sys.argv[1]))
assert info["planner"]["method"] == "lead", info["planner"]
assert info["lead_weights"]["path"].endswith("models/qnet-lead.json"), info.get("lead_weights")
assert info["weights"]["path"].endswith("models/qnet-default.json"), info["weights"]
print(f"test-container: default method lead, lead weights {info['lead_weights']['sha256'][:12]}")
PY

# fa-bridge from the same image, configured by environment as in compose.yaml: a person walks along +x at
# 0.5 m/s with the robot 1.2 m ahead; datagrams carry wall-clock stamps (the UDP adapter runs on a live clock).
bridge_in=$(freeport DGRAM)
bridge_out=$(freeport DGRAM)
podman run -d --name "$name-bridge" --network host --read-only --cap-drop ALL --security-opt no-new-privileges \
  --entrypoint /usr/local/bin/fa-bridge -e FA_SERVER="$url" -e FA_BRIDGE_ADAPTER=udp \
  -e FA_BRIDGE_UDP_LISTEN="127.0.0.1:$bridge_in" -e FA_BRIDGE_UDP_SEND="127.0.0.1:$bridge_out" -e FA_BRIDGE_MAP= \
  "$image" >/dev/null || fail "podman run fa-bridge"
/usr/bin/python3 - "$bridge_in" "$bridge_out" <<'PY' || { podman logs "$name-bridge" >&2; fail "fa-bridge sent no goal ahead of the person"; }
import json, socket, sys, time
bridge_in, bridge_out = int(sys.argv[1]), int(sys.argv[2])
rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
rx.bind(("127.0.0.1", bridge_out))
rx.settimeout(0.05)
tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
t0 = time.time()
while time.time() - t0 < 15:
    t = time.time()
    px = 0.5 * (t - t0)
    msgs = [{"type": "odom", "t": t, "x": px + 1.2, "y": 0.0, "theta": 0.0},
            {"type": "person", "t": t, "x": px, "y": 0.0, "theta": 0.0, "id": "1"}]
    tx.sendto("\n".join(json.dumps(m) for m in msgs).encode(), ("127.0.0.1", bridge_in))
    try:
        for line in rx.recv(65536).decode().splitlines():
            m = json.loads(line)
            if m.get("type") == "goal":
                assert m["frame"] == "map", m
                assert m["x"] > px, f"goal {m} not ahead of the person at x={px:.2f}"
                print(f"test-container: fa-bridge goal ({m['x']:.2f}, {m['y']:.2f}) for the person at x={px:.2f}, "
                      f"{time.time() - t0:.1f} s after the first datagram")
                sys.exit(0)
    except socket.timeout:
        pass
sys.exit(1)
PY
podman stop -t 10 "$name-bridge" >/dev/null
[ "$(podman inspect --format '{{.State.ExitCode}}' "$name-bridge")" = 0 ] \
  || { podman logs "$name-bridge" >&2; fail "fa-bridge exit code after SIGTERM"; }
say "fa-bridge: SIGTERM: exit 0"

# The image's fa-bridge in its ros2 mode (Cyclone DDS), configured as compose's fa-bridge-ros2 but with
# --network none: the container's own namespace has only loopback, so no DDS discovery packet can leave the
# machine. It must create its participant on the domain asked, publish its first state, and stop cleanly.
# (The DDS interoperability itself is tested by ctest's Ros2FastDds/Ros2Cyclone tests.)
podman run -d --name "$name-ros2" --network none --read-only --cap-drop ALL --security-opt no-new-privileges \
  --entrypoint /usr/local/bin/fa-bridge -e FA_SERVER=http://127.0.0.1:9 -e FA_BRIDGE_ADAPTER=ros2 \
  -e ROS_DOMAIN_ID=7 -e CYCLONEDDS_URI= "$image" >/dev/null || fail "podman run fa-bridge --adapter ros2"
# The log is read into a variable before grep: under `set -o pipefail`, `podman logs | grep -q` fails when grep
# stops at a match while podman is still writing (SIGPIPE), which once failed a CI run whose log had both lines.
# The deadline is wall-clock, not a count of polls, since each `podman logs` takes its own time.
ros2_log() { podman logs "$name-ros2" 2>&1; }
t_ros2=$SECONDS
until grep -q 'state: waiting: no transform map -> base_link' <<<"$(ros2_log)"; do
  [ $((SECONDS - t_ros2)) -lt 60 ] || break
  [ "$(podman inspect --format '{{.State.Running}}' "$name-ros2")" = true ] || break
  sleep 0.2
done
ros2_s=$((SECONDS - t_ros2))
log=$(ros2_log)
grep -q '^fa-bridge: ROS 2 node /fa_bridge on DDS domain 7' <<<"$log" \
  && grep -q 'state: waiting: no transform map -> base_link' <<<"$log" \
  || { printf '%s\n' "$log" >&2; fail "fa-bridge's ros2 mode did not start on domain 7"; }
podman stop -t 10 "$name-ros2" >/dev/null
[ "$(podman inspect --format '{{.State.ExitCode}}' "$name-ros2")" = 0 ] \
  || { podman logs "$name-ros2" >&2; fail "fa-bridge ros2 exit code after SIGTERM"; }
say "fa-bridge --adapter ros2: participant on domain 7, state published within ${ros2_s} s, SIGTERM: exit 0"

# SIGTERM to PID 1: a clean exit (0) well inside podman's 10 s before SIGKILL.
t_stop=$(date +%s%N)
podman stop -t 10 "$name" >/dev/null
stop_ms=$((($(date +%s%N) - t_stop) / 1000000))
exit_code=$(podman inspect --format '{{.State.ExitCode}}' "$name")
podman logs "$name" 2>&1 | tail -3 | sed 's/^/  log: /'
[ "$exit_code" = 0 ] || fail "exit code $exit_code after SIGTERM"
[ $stop_ms -lt 5000 ] || fail "stop took $stop_ms ms"
say "SIGTERM: exit 0 after $stop_ms ms"
say "PASS in $(($(date +%s) - t0)) s (base image $((t_base - t0)) s, image build $((t_build - t_base)) s)"
