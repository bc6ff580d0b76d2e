#!/usr/bin/env bash
# Tests load.sh's verdict against tests/load/stub_server.py (a short saturation and soak each): a server that
# starts answering 500 during the soak, or closes connections without an answer, must fail the run; a healthy
# one must pass it. Usage: load_verdict_test.sh ok|5xx|reset   (ctest runs each as load.verdict_<mode>)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
mode=$1
out=$(mktemp -d /tmp/fa_load_verdict_XXXXXX)
trap 'rm -rf "$out"' EXIT
set +e
# The stub misbehaves 4 s in: after the 2 s saturation, inside the 5 s soak.
STUB_MODE=$mode STUB_FAIL_AFTER=4 FA_SERVER=$ROOT/tests/load/stub_server.py OUT=$out LOAD_SECONDS=2 SOAK_SECONDS=5 \
  SOAK_SAMPLE_SECONDS=1 LOAD_CONNECTIONS=4 "$ROOT/tests/load/load.sh" >"$out/log" 2>&1
rc=$?
set -e
cat "$out/log"
case $mode in
  ok) [ $rc = 0 ] || { echo "verdict: a healthy server failed the run (rc $rc)"; exit 1; } ;;
  5xx) [ $rc != 0 ] && grep -q 'FAIL: soak had bad_5xx=' "$out/log" ||
    { echo "verdict: 500s during the soak did not fail the run (rc $rc)"; exit 1; } ;;
  reset) [ $rc != 0 ] && grep -q 'FAIL: soak had socket_errors=' "$out/log" ||
    { echo "verdict: dropped connections during the soak did not fail the run (rc $rc)"; exit 1; } ;;
  *) echo "usage: $0 ok|5xx|reset"; exit 2 ;;
esac
echo "verdict: $mode: as expected (rc $rc)"
