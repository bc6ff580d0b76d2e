#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (-DFA_SANITIZE=ON) in build-asan and
# runs the whole ctest suite under them. Any ASan report (heap/stack/global overflow, use after free, leak)
# or UBSan report (-fno-sanitize-recover: overflow, bad shift, misaligned or null access, bad enum/bool, ...)
# aborts the process, so its test fails. The Google Benchmark programs are skipped (FA_BUILD_BENCH=OFF).
#   scripts/sanitize.sh                 # configure, build, test
#   SANITIZE_BUILD_DIR=/tmp/asan CXX=clang++-14 scripts/sanitize.sh -R planner   # extra args go to ctest
# Warnings are not errors here (GCC reports sanitizer-only false positives); the normal build checks them.
# Env: SANITIZE_BUILD_DIR (default <repo>/build-asan), SANITIZE_JOBS (default 2), CXX, FA_DATA_DIR.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${SANITIZE_BUILD_DIR:-$ROOT/build-asan}
JOBS=${SANITIZE_JOBS:-2}

t0=$(date +%s)
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFA_SANITIZE=ON -DFA_WERROR=OFF \
  -DFA_BUILD_BENCH=OFF -DFA_ROS=OFF ${CXX:+-DCMAKE_CXX_COMPILER=$CXX} \
  ${FA_DATA_DIR:+-DFA_DATA_DIR=$FA_DATA_DIR} >/dev/null
# gtest_discover_tests runs each test binary once at build time; the same options apply there.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1:detect_invalid_pointer_pairs=0:print_summary=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1:print_summary=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-print_suppressions=0}
nice cmake --build "$BUILD" -j"$JOBS"
t1=$(date +%s)
echo "sanitize: build $((t1 - t0)) s"
# Sanitized code runs 2-5x slower; ctest's per-test timeouts are scaled up accordingly.
ctest --test-dir "$BUILD" --output-on-failure -j"$JOBS" --timeout 900 "$@"
t2=$(date +%s)
echo "sanitize: tests $((t2 - t1)) s, total $((t2 - t0)) s"
