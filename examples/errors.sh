#!/usr/bin/env bash
# One request per error class; every answer is application/problem+json with a JSON pointer where one applies.
set -uo pipefail
. "$(dirname "$0")/common.sh"
show() { echo "== $1"; shift; curl -sS -i "$@" | sed -n '1p;/^{/p'; echo; }
J=(-H 'Content-Type: application/json')
show "400 malformed JSON"    "${J[@]}" -d '{"robot":' "$FA_URL/v1/plan"
show "400 schema violation"  "${J[@]}" -d '{"robot":{"x":"0","y":0,"theta":0},"human":{"history":[]}}' "$FA_URL/v1/plan"
show "422 history not increasing" "${J[@]}" \
  -d '{"robot":{"x":0,"y":0,"theta":0},"human":{"history":[{"t":1,"x":1,"y":0},{"t":1,"x":1.3,"y":0}]}}' "$FA_URL/v1/plan"
show "422 expansions above the cap" "${J[@]}" \
  -d '{"robot":{"x":0,"y":0,"theta":0},"human":{"history":[{"t":0,"x":1,"y":0},{"t":1,"x":1.3,"y":0}]},"options":{"expansions":99999999}}' "$FA_URL/v1/plan"
show "404 unknown map" "${J[@]}" \
  -d '{"robot":{"x":0,"y":0,"theta":0},"human":{"history":[{"t":0,"x":1,"y":0},{"t":1,"x":1.3,"y":0}]},"map":{"id":"atlantis"}}' "$FA_URL/v1/plan"
show "405 wrong method"        "$FA_URL/v1/plan"
show "415 wrong content type"  -H 'Content-Type: text/plain' -d 'hello' "$FA_URL/v1/plan"
