#!/usr/bin/env bash
# Sweep runner benchmarks (numbers for tools/BENCHMARKS.md). Prints a table:
#   - 200 ideal cases of the paper scene shortened to 10 s: `sweep --jobs 1` against 200
#     `formation run` processes doing the same, the runner's per-case overhead (wall time per
#     case minus the simulation's own wall time), and `--jobs 2` against `--jobs 1`;
#   - 20 bullet cases of the same scene: `--jobs 2` against `--jobs 1`.
#   tools/bench_sweep.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
formation=$build/formation
[ -x "$formation" ] || { echo "bench_sweep: $formation is missing; run tools/setup.sh" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$PWD/scenes/paper_square.yaml

write_sweep() {  # name backend samples
  cat > "$work/$1.yaml" <<SWEEP
name: $1
scene: $scene
backends: [$2]
set: {time.duration: 10}
random:
  samples: $3
  seed: 1
  draw:
    leader.start.x: {uniform: [3.5, 4.5]}
SWEEP
}
seconds() { python3 -c 'import sys,time; print(time.monotonic())'; }
timed() {  # command... -> wall seconds
  local start end
  start=$(seconds); "$@" >/dev/null 2>&1; end=$(seconds)
  python3 -c "print(f'{$end - $start:.3f}')"
}
mean_wall() {  # timings.csv -> mean simulation wall time per case [s]
  python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(f'{sum(float(x[\"wall_time\"]) for x in r)/len(r):.5f}')" "$1"
}

write_sweep ideal200 ideal 200
write_sweep bullet20 bullet 20
jobs1=$(timed "$formation" sweep "$work/ideal200.yaml" --jobs 1 -q --out "$work/i1")
jobs2=$(timed "$formation" sweep "$work/ideal200.yaml" --jobs 2 -q --out "$work/i2")
simulate=$(mean_wall "$work/i1/timings.csv")
processes=$(timed bash -c "for i in \$(seq 200); do '$formation' run '$scene' --duration 10 -q --force --out '$work/p' || exit 1; done")
bullet1=$(timed "$formation" sweep "$work/bullet20.yaml" --jobs 1 -q --out "$work/b1")
bullet2=$(timed "$formation" sweep "$work/bullet20.yaml" --jobs 2 -q --out "$work/b2")
cmp -s "$work/i1/results.csv" "$work/i2/results.csv" || { echo "bench_sweep: jobs 1 and 2 differ" >&2; exit 1; }

python3 - "$jobs1" "$jobs2" "$simulate" "$processes" "$bullet1" "$bullet2" <<'PY'
import sys
jobs1, jobs2, simulate, processes, bullet1, bullet2 = map(float, sys.argv[1:])
overhead = jobs1 / 200 - simulate
print(f"| measurement | value | target |")
print(f"| --- | --- | --- |")
print(f"| 200 ideal cases (10 s paper scene), sweep --jobs 1 | {jobs1:.2f} s | |")
print(f"| same, 200 `formation run` processes | {processes:.2f} s | |")
print(f"| processes / sweep --jobs 1 | {processes / jobs1:.2f}x | >= 1.5x |")
print(f"| simulation wall per case (timings.csv) | {simulate * 1e3:.2f} ms | |")
print(f"| runner overhead per case (wall/case - simulation) | {overhead * 1e3:.2f} ms | < 2 ms |")
print(f"| 200 ideal cases, --jobs 2 | {jobs2:.2f} s ({jobs1 / jobs2:.2f}x of --jobs 1) | >= 1.8x |")
print(f"| 20 bullet cases, --jobs 1 / --jobs 2 | {bullet1:.2f} s / {bullet2:.2f} s ({bullet1 / bullet2:.2f}x) | >= 1.8x |")
PY
