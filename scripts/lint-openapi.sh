#!/usr/bin/env bash
# Lints schemas/openapi.yaml (and the JSON Schemas it references) with Redocly CLI, pinned in
# schemas/package.json; schemas/redocly.yaml holds the rules (recommended-strict: any problem fails).
# Needs node and npm; the first run installs the linter into schemas/node_modules (npm ci).
set -euo pipefail
cd "$(dirname "$0")/../schemas"
command -v npm >/dev/null || { echo "lint-openapi: npm is not installed"; exit 2; }
[ -x node_modules/.bin/redocly ] || npm ci --no-audit --no-fund --loglevel=error
# The CLI prints a banner about Node.js versions and may ask to send usage data: neither belongs in CI logs.
REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true node_modules/.bin/redocly lint openapi.yaml --format=stylish
