#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and runs
# the unit tests there. -O0: it compiles in about half the time of -O1 under the sanitizers
# (the build, not the tests, is most of this step), and the tests are bound by process starts,
# HDF5 and python fixtures rather than by our code's speed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0" \
  -DSILOSENSE_SANITIZE=ON -DSILOSENSE_BUILD_BENCH=OFF -DSILOSENSE_TEST_LABELS=unit > /dev/null
cmake --build "$root/build-asan" -j "$jobs" --target silosense_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=suppressions="$root/scripts/lsan.supp" \
  ctest --test-dir "$root/build-asan" -L unit --output-on-failure -j "$jobs"
