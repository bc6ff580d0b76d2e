#!/usr/bin/env bash
# A plan in the furnished house map (aws_small_house), only the root-to-goal branch of the tree.
# Run it twice: the first answer says "map_cache": "miss", the second "hit".
set -euo pipefail
. "$(dirname "$0")/common.sh"
curl -fsS -H 'Content-Type: application/json' --data @"$HERE/requests/plan_house.json" "$FA_URL/v1/plan" | pretty
