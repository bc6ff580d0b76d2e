#!/usr/bin/env bash
# Checks that the C++ sources follow .clang-format (clang-format 14, Debian's clang-format package).
#   scripts/check-format.sh            # every tracked *.cpp/*.hpp: lists the files that differ, exit 1 if any
#   scripts/check-format.sh --fix [paths...]   # reformats the given files or folders (default: all) in place
#   scripts/check-format.sh [paths...]         # checks only those files or folders
# Env: CLANG_FORMAT (default clang-format-14, else clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
if [ "${1:-}" = --fix ]; then fix=1; shift; fi
cf=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || true)}
[ -n "$cf" ] || { echo "check-format: clang-format is not installed (apt-get install clang-format)"; exit 2; }
mapfile -t files < <(git ls-files -- "${@:-.}" | grep -E '\.(cpp|hpp|h|cc)$' || true)
[ ${#files[@]} -gt 0 ] || { echo "check-format: no C++ files under ${*:-.}"; exit 0; }
if [ $fix = 1 ]; then
  "$cf" -i --style=file "${files[@]}"
  echo "check-format: reformatted ${#files[@]} files"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$cf" --style=file --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'check-format: not formatted: %s\n' "${bad[@]}"
  echo "check-format: ${#bad[@]} of ${#files[@]} files differ from .clang-format ($("$cf" --version | head -1));" \
    "scripts/check-format.sh --fix FILE... rewrites them"
  exit 1
fi
echo "check-format: ${#files[@]} files follow .clang-format"
