#!/usr/bin/env bash
# Regenerates examples/results/ (REPORT.md, runs.csv, figures/, steps/) from examples/scenarios/suite.yaml:
# builds fa-sim, rewrites the synthetic maps, runs the whole suite (about 1-3 minutes on 2 cores).
# Usage: scripts/report.sh [fa-sim report options, e.g. --server http://127.0.0.1:8080 --seeds 20 --jobs 2]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FA_BUILD_DIR:-build}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${FA_DATA_DIR:+-DFA_DATA_DIR=$FA_DATA_DIR}
fi
cmake --build "$build" -j "${FA_JOBS:-2}" --target fa-sim
"$build"/examples/sim/fa-sim make-maps examples/scenarios/maps > /dev/null
rm -rf examples/results/figures examples/results/steps
time "$build"/examples/sim/fa-sim report --out examples/results "$@"
