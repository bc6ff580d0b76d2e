#!/usr/bin/env bash
# Installs what the tests need, builds (warnings are errors) and runs the whole ctest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh all
scripts/build.sh -DFA_WERROR=ON
ctest --test-dir "${FA_BUILD_DIR:-build}" --output-on-failure -j "${FA_JOBS:-$(nproc)}" "$@"
