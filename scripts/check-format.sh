#!/usr/bin/env bash
# Fails when a tracked C++ file differs from what clang-format (the root .clang-format) makes of
# it; `scripts/check-format.sh --fix` rewrites them in place.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
command -v clang-format > /dev/null || { echo "check-format: clang-format not found (Debian package clang-format)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.h')
if [[ ${1:-} == --fix ]]; then
  clang-format -i "${files[@]}"
  exit 0
fi
if ! clang-format --dry-run --Werror "${files[@]}" 2> format.log; then
  grep -oE '^[^:]+:[0-9]+' format.log | cut -d: -f1 | sort -u | sed 's/^/check-format: not formatted: /' >&2
  rm -f format.log
  echo "check-format: run scripts/check-format.sh --fix" >&2
  exit 1
fi
rm -f format.log
echo "check-format: ${#files[@]} files formatted"
