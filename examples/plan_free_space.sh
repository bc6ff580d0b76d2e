#!/usr/bin/env bash
# A plan with no map (obstacle-free space) and the whole search tree in the answer.
set -euo pipefail
. "$(dirname "$0")/common.sh"
curl -fsS -H 'Content-Type: application/json' -H 'X-Request-ID: example-free-space' \
  --data @"$HERE/requests/plan_free_space.json" "$FA_URL/v1/plan" | pretty
