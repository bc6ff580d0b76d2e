#!/bin/sh
# Runs viewer_test.mjs (arguments passed through), installing playwright-core from package-lock.json first
# when node_modules is missing.
set -e
cd "$(dirname "$0")"
if [ ! -d node_modules/playwright-core ]; then
  npm ci --no-audit --no-fund --loglevel=error
fi
exec node viewer_test.mjs "$@"
