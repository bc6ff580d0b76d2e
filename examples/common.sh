# Sourced by the example scripts: where the server is. Override with FA_URL=http://host:port.
FA_URL=${FA_URL:-http://127.0.0.1:8080}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Pretty-print JSON when jq is installed; plain output otherwise.
pretty() { if command -v jq > /dev/null; then jq .; else cat; echo; fi; }
# Map writes need the server's write token: FA_WRITE_TOKEN_FILE names the same file as its --write-token-file.
# curl reads the header from a file (-H @file), so the token never shows in the process list.
AUTH=()
if [ -n "${FA_WRITE_TOKEN_FILE:-}" ]; then
  FA_AUTH_HEADER=$(mktemp)
  trap 'rm -f "$FA_AUTH_HEADER"' EXIT
  printf 'Authorization: Bearer %s\n' "$(tr -d '\r\n' < "$FA_WRITE_TOKEN_FILE")" > "$FA_AUTH_HEADER"
  AUTH=(-H "@$FA_AUTH_HEADER")
fi
