#!/usr/bin/env bash
# Set up and build if needed, then run the whole test suite under CTest.
#   tools/test.sh [extra cmake -D options...]             Release build in build/
#   tools/test.sh --sanitize [extra cmake -D options...]  AddressSanitizer + UBSan build in
#                                                         build-sanitize/ (the renderer and
#                                                         Bullet included)
#   tools/test.sh --stress [extra cmake -D options...]    the tests that start processes, send
#                                                         signals, race writers or compare
#                                                         goldens, three times: plainly, with
#                                                         every core busy, and pinned to one
#                                                         core (taskset -c 0)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
export FORMATION_SETUP_TESTS=1  # tools/setup.sh installs what only the tests need (chromium)

# What --stress runs: every test whose outcome could hang on timing (processes started and
# signalled, writers racing for a directory, kills at drawn moments, sweeps interrupted and
# resumed, Slurm jobs polled) or on the host (the goldens), and the Python package, whose
# Ctrl-C test signals a running interpreter; and a report's 3-D replay used in a browser, whose clock
# runs on the browser's frames.
stress_tests='^(RunDirectory|Fault|Signals/StopSignal|Golden)\.|^Sweep\.AnInterrupted|^LocalSlurm\.|^python_package$|^Report\.ThePaperScenesPageOpensWithAReplayOfAnyMoment$'

stress_pass() {
  local name=$1
  shift
  echo "test.sh --stress: $name" >&2
  "$@" ctest --test-dir build --output-on-failure --no-tests=error -j "$jobs" -R "$stress_tests"
}

if [ "${1:-}" = "--sanitize" ]; then
  shift
  export FORMATION_BUILD_DIR=build-sanitize
  tools/setup.sh -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORMATION_SANITIZE=ON \
    -DFORMATION_BUILD_BENCHMARKS=OFF "$@"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-sanitize --output-on-failure --no-tests=error -j "$jobs"
elif [ "${1:-}" = "--stress" ]; then
  shift
  tools/setup.sh "$@"
  stress_pass "plainly" env
  # One busy loop per core, at the tests' own priority, for as long as the pass lasts.
  busy=()
  for _ in $(seq "$jobs"); do
    sh -c 'while :; do :; done' &
    busy+=($!)
  done
  trap 'kill "${busy[@]}" 2>/dev/null || true' EXIT
  status=0
  stress_pass "with all $jobs cores busy" env || status=$?
  kill "${busy[@]}" 2>/dev/null || true
  wait "${busy[@]}" 2>/dev/null || true
  trap - EXIT
  [ "$status" -eq 0 ] || exit "$status"
  stress_pass "pinned to one core" taskset -c 0
else
  tools/setup.sh "$@"
  ctest --test-dir build --output-on-failure --no-tests=error -j "$jobs"
fi
