#!/usr/bin/env bash
# Liveness, readiness, service info and metrics.
set -euo pipefail
. "$(dirname "$0")/common.sh"
curl -fsS "$FA_URL/livez"; echo
curl -fsS "$FA_URL/readyz"; echo
curl -fsS "$FA_URL/v1/info" | pretty
curl -fsS "$FA_URL/metrics" | grep -E '^followahead_(http_requests_total|plans_total|map_)' || true
