#!/usr/bin/env bash
# Set up and build if needed, then run the whole test suite under CTest.
#   tools/test.sh [extra cmake -D options...]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh "$@"
ctest --test-dir build --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
