#!/usr/bin/env bash
# Installs the build packages, builds, and starts fa-server on its bundled defaults
# (models/qnet-default.json, examples/maps/, http://127.0.0.1:8080). Extra args go to fa-server.
# A server without a write token takes no map writes; this development run on loopback allows them without one
# (--allow-anonymous-writes) unless a token is given (--write-token-file or FA_WRITE_TOKEN_FILE) or it listens
# on another address (--host, FA_HOST).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh core
scripts/build.sh
extra=()
case " $* " in
  *" --write-token-file"* | *" --host"* | *" --allow-anonymous-writes "*) ;;
  *) if [ -z "${FA_WRITE_TOKEN_FILE:-}" ] && [ "${FA_HOST:-127.0.0.1}" = 127.0.0.1 ]; then
       extra=(--allow-anonymous-writes)
     fi ;;
esac
exec "${FA_BUILD_DIR:-build}"/server/fa-server "${extra[@]}" "$@"
