#!/usr/bin/env bash
# The house plan drawn by the server (POST /v1/plan/render): plan.png in the current folder, plus the map's
# bare grid (GET /v1/maps/{id}/image) as house.png. The viewer page itself is at $FA_URL/.
set -euo pipefail
. "$(dirname "$0")/common.sh"
curl -fsS -H 'Content-Type: application/json' --data @"$HERE/requests/plan_house.json" -D - -o plan.png \
  "$FA_URL/v1/plan/render" | grep -i '^x-plan'
curl -fsS -D - -o house.png "$FA_URL/v1/maps/aws_small_house/image" | grep -i '^x-map'
echo "wrote plan.png and house.png; open $FA_URL/ for the interactive viewer"
