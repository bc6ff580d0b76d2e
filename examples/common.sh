# Sourced by the example scripts: where the server is. Override with FA_URL=http://host:port.
FA_URL=${FA_URL:-http://127.0.0.1:8080}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Pretty-print JSON when jq is installed; plain output otherwise.
pretty() { if command -v jq > /dev/null; then jq .; else cat; echo; fi; }
