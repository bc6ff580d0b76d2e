#!/usr/bin/env bash
# Installs the build packages, builds, and starts fa-server on its bundled defaults
# (models/qnet-default.json, examples/maps/, http://127.0.0.1:8080). Extra args go to fa-server.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh core
scripts/build.sh
exec "${FA_BUILD_DIR:-build}"/server/fa-server "$@"
