#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan/ and runs
# the unit tests there. -O0: under the sanitizers a file compiles in about half the time it takes
# at -O1 (json_reader.cpp 12.7 s against 21.0 s, its test 16.4 s against 32.6 s), and the build
# is most of this step. The modules the tests spend their time in stay at -O1 (CMakeLists.txt).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0" \
  -DSILOSENSE_SANITIZE=ON -DSILOSENSE_BUILD_BENCH=OFF -DSILOSENSE_TEST_LABELS=unit > /dev/null
cmake --build "$root/build-asan" -j "$jobs" --target silosense_tests
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 LSAN_OPTIONS=suppressions="$root/scripts/lsan.supp" \
  ctest --test-dir "$root/build-asan" -L unit --output-on-failure -j "$jobs"
