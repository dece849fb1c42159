#!/usr/bin/env bash
# Installs what is missing, builds silosense, runs the test suite (labels unit, verification,
# regression; 'long' tests are off unless SILOSENSE_LONG_TESTS=ON). Exits non-zero on any failure.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
long=${SILOSENSE_LONG_TESTS:-OFF}
"$root/scripts/build.sh" -DSILOSENSE_LONG_TESTS="$long"
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"
