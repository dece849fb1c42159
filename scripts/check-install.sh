#!/usr/bin/env bash
# Installs the build in build/ into a scratch prefix, then configures, builds and runs the
# consumer project tests/install against it: the installed package must stand on its own.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
cmake -S "$root/tests/install" -B "$scratch/consumer" -DCMAKE_PREFIX_PATH="$scratch/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$scratch/configure.log" 2>&1 || { cat "$scratch/configure.log"; exit 1; }
cmake --build "$scratch/consumer" -j "$(nproc 2>/dev/null || echo 2)" > "$scratch/build.log" 2>&1 \
  || { cat "$scratch/build.log"; exit 1; }
"$scratch/consumer/consumer"
test -x "$scratch/prefix/bin/silosense"
"$scratch/prefix/bin/silosense" --help > /dev/null
echo "check-install: the installed package builds a consumer and runs"
