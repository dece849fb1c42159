#!/usr/bin/env bash
# Configures and builds silosense into build/ (Release). Extra arguments go to cmake's configure.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release "$@" > "$root/build.configure.log" 2>&1 \
  || { cat "$root/build.configure.log" >&2; exit 1; }
cmake --build "$root/build" -j "$jobs"
