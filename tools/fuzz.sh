#!/usr/bin/env bash
# Builds the libFuzzer targets with clang 14 (ASan + UBSan) in build-fuzz/ and runs each for a
# bounded time on a corpus seeded from scenes/ and models/. A crash or hang is copied to
# tests/fuzz_regressions/<target>/ (which tests/app/fuzz_regression_test.cc replays) and the
# script fails.
#   tools/fuzz.sh [seconds per target, default 60]     (FUZZ_SEED=N for a repeatable run)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
missing=()
for package in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi
tools/setup.sh >/dev/null  # the other build dependencies
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFORMATION_FUZZ=ON -DFORMATION_BUILD_TESTS=OFF -DFORMATION_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target scene_fuzz expression_fuzz model_fuzz trajectory_fuzz \
  urdf_fuzz >/dev/null
export LSAN_OPTIONS=suppressions=$PWD/tools/lsan.supp
status=0
for target in scene_fuzz expression_fuzz model_fuzz trajectory_fuzz urdf_fuzz; do
  corpus=build-fuzz/corpus/$target
  mkdir -p "$corpus" "tests/fuzz_regressions/$target"
  case $target in
    scene_fuzz) cp scenes/*.yaml tests/bad_input/*.yaml "$corpus/" ;;
    expression_fuzz) for e in '-5*sin(t/5)' 't/5' 'sin(t)' 't < 15 ? t : 15 + 8*sin((t-15)/8)' '1/(t-1)' 'sqrt(t)^2'; do
        printf '%s' "$e" > "$corpus/$(printf '%s' "$e" | md5sum | cut -c1-8)"; done ;;
    model_fuzz) { printf '\x01'; cat models/diffbot.yaml; } > "$corpus/model"
                { printf '\x00'; cat models/diffbot_chassis.obj; } > "$corpus/chassis"
                { printf '\x00'; cat models/diffbot_wheel.obj; } > "$corpus/wheel" ;;
    trajectory_fuzz) cp tools/fuzz/seeds/trajectory.csv "$corpus/" ;;
    # The shipped robots' URDFs (kind 0) and sidecars (1), and STL meshes (2), binary and
    # ASCII, made from the Burger's wheel.
    urdf_fuzz) for robot in models/*/*.urdf; do
                 { printf '\x00'; cat "$robot"; } > "$corpus/urdf_$(basename "$robot" .urdf)"
                 { printf '\x01'; cat "${robot%.urdf}.formation.yaml"; } > "$corpus/sidecar_$(basename "$robot" .urdf)"
               done
               cp tools/fuzz/seeds/stl_* "$corpus/" ;;
  esac
  log=build-fuzz/$target.log
  if ! build-fuzz/$target "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -seed="${FUZZ_SEED:-0}" \
       -artifact_prefix="tests/fuzz_regressions/$target/" -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz: $target found a problem; see $log and tests/fuzz_regressions/$target/" >&2
    tail -n 30 "$log" >&2
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $target: $runs executions in ${seconds} s"
done
exit $status
