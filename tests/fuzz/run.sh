#!/usr/bin/env bash
# Builds the libFuzzer harnesses in a clang build dir (build-fuzz: the libraries instrumented for coverage,
# ASan and UBSan) and runs each harness for FUZZ_SECONDS (default 60). Fails on any crash, leak, timeout,
# out-of-memory or UBSan report; the input that did it is left in build-fuzz/fuzz-artifacts/.
#   tests/fuzz/run.sh                    # all harnesses, 60 s each
#   FUZZ_SECONDS=10 tests/fuzz/run.sh fuzz_weights fuzz_map_image
# Env: FUZZ_SECONDS, FUZZ_BUILD_DIR (default <repo>/build-fuzz), FUZZ_JOBS (build parallelism, default 2),
#      CXX_FUZZ (default clang++-14), FA_DATA_DIR, FUZZ_SEED (libFuzzer's -seed; default 0 = a new
#      random seed each run; CI fixes it so that a run can be repeated on another machine).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
SECS=${FUZZ_SECONDS:-60}
CXX_FUZZ=${CXX_FUZZ:-clang++-14}
ALL=(fuzz_weights fuzz_map_image fuzz_map_yaml fuzz_octomap_bt fuzz_plan_request fuzz_map_upload)
if [ $# -gt 0 ]; then HARNESSES=("$@"); else HARNESSES=("${ALL[@]}"); fi

t0=$(date +%s)
# fuzzer-no-link: coverage instrumentation for the libraries; the harnesses themselves link -fsanitize=fuzzer.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DFA_BUILD_BENCH=OFF -DFA_ROS=OFF \
  ${FA_DATA_DIR:+-DFA_DATA_DIR=$FA_DATA_DIR} >/dev/null
nice cmake --build "$BUILD" -j"${FUZZ_JOBS:-2}" --target "${HARNESSES[@]}"
t1=$(date +%s)
echo "build: $((t1 - t0)) s"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
mkdir -p "$BUILD/fuzz-artifacts" "$BUILD/fuzz-logs"
summary=()
failed=0
for h in "${HARNESSES[@]}"; do
  work="$BUILD/fuzz-corpus/$h"   # new inputs go here, never into the committed seeds
  mkdir -p "$work"
  seeds="$ROOT/tests/fuzz/corpus/$h"
  extra=()
  [ -d "$ROOT/tests/fuzz/regressions/$h" ] && extra+=("$ROOT/tests/fuzz/regressions/$h")
  dict=()
  [ -f "$ROOT/tests/fuzz/dict/$h.dict" ] && dict=(-dict="$ROOT/tests/fuzz/dict/$h.dict")
  log="$BUILD/fuzz-logs/$h.log"
  echo "== $h: ${SECS} s"
  set +e
  # -timeout: one input running 10 s is a hang; -rss_limit_mb/-malloc_limit_mb: a small input that makes
  # the loader allocate gigabytes is a finding (a 4 MB upload must not take the server down).
  "$BUILD/tests/fuzz/$h" -seed="${FUZZ_SEED:-0}" -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$BUILD/fuzz-artifacts/$h-" "${dict[@]}" \
    "$work" "$seeds" "${extra[@]}" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  speed=$(grep -a -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -a -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo "?")
  if [ $rc -ne 0 ]; then
    failed=1
    summary+=("$h: FAILED (rc $rc) after $execs executions; see $log and $BUILD/fuzz-artifacts/")
    grep -a -E 'ERROR|SUMMARY|runtime error|fuzz_[a-z_]*:' "$log" | head -5 || true
  else
    summary+=("$h: ok, $execs executions ($speed/s), coverage $cov edges, corpus $(ls "$work" | wc -l) files")
  fi
done
echo
printf '%s\n' "${summary[@]}"
echo "total: $(( $(date +%s) - t0 )) s"
exit $failed
