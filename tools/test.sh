#!/usr/bin/env bash
# Set up and build if needed, then run the whole test suite under CTest.
#   tools/test.sh [extra cmake -D options...]             Release build in build/
#   tools/test.sh --sanitize [extra cmake -D options...]  AddressSanitizer + UBSan build in
#                                                         build-sanitize/ (the renderer and
#                                                         Bullet included)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
export FORMATION_SETUP_TESTS=1  # tools/setup.sh installs what only the tests need (chromium)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  export FORMATION_BUILD_DIR=build-sanitize
  tools/setup.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORMATION_SANITIZE=ON \
    -DFORMATION_BUILD_BENCHMARKS=OFF "$@"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-sanitize --output-on-failure --no-tests=error -j "$jobs"
else
  tools/setup.sh "$@"
  ctest --test-dir build --output-on-failure --no-tests=error -j "$jobs"
fi
