#!/usr/bin/env bash
# A plan with the person's future given by the caller (human.prediction replaces the predictor), plain MCTS
# with a fixed seed, and no tree in the answer.
set -euo pipefail
. "$(dirname "$0")/common.sh"
curl -fsS -H 'Content-Type: application/json' --data @"$HERE/requests/plan_prediction.json" "$FA_URL/v1/plan" | pretty
