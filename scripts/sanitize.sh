#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and runs
# the unit tests there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILOSENSE_SANITIZE=ON \
  -DSILOSENSE_BUILD_BENCH=OFF > /dev/null
cmake --build "$root/build-asan" -j "$(nproc 2>/dev/null || echo 2)"
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir "$root/build-asan" -L unit --output-on-failure \
  -j "$(nproc 2>/dev/null || echo 2)"
