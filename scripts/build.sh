#!/usr/bin/env bash
# Configures and builds followahead into ${FA_BUILD_DIR:-build} (Release, Ninja). Extra args go to cmake.
# Configuring every time is cheap (about a second) and picks up folders added since the last build.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${FA_BUILD_DIR:-build}
jobs=${FA_JOBS:-$(nproc)}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${FA_BUILD_TYPE:-Release}" "$@"
else
  cmake -S . -B "$build" "$@"
fi
cmake --build "$build" -j "$jobs"
