#!/usr/bin/env bash
# Sweep runner benchmarks (numbers for tools/BENCHMARKS.md). Prints a table:
#   - 200 ideal cases of the paper scene shortened to 10 s: `sweep --jobs 1` against 200
#     `formation run` processes doing the same, the runner's per-case overhead (a case through
#     the runner's path minus RunScene of it in memory, both from build/sweep_bench), and `--jobs 2` against
#     `--jobs 1`;
#   - 20 bullet cases of the same scene: `--jobs 2` against `--jobs 1`.
# Each time is the fastest of 5 (this VM's wall times vary by up to 40 % from run to run:
# other tenants' load), the two sides of each ratio measured one after the other.
#   - with --large: a 10^5-case ideal sweep of 1 s scenes (outputs: summary): the runner's
#     peak memory at 10^4 and 10^5 cases (flat: nothing kept per case), and `collect` of it.
#     Takes a few minutes and ~3 GB of disk under $TMPDIR.
#   tools/bench_sweep.sh [--large] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
large=0
if [ "${1:-}" = "--large" ]; then large=1; shift; fi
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
# Bash's own clock: starting a process to read one (python3 takes ~0.3 s to start here) would
# add its start-up to every measurement.
seconds() { echo "$EPOCHREALTIME"; }
timed() {  # out_dir command... -> the fastest wall time of $repeats [s], out_dir removed before each
  local out=$1 best="" start end
  shift
  for _ in $(seq "$repeats"); do
    rm -rf "$out"
    start=$(seconds); "$@" >/dev/null 2>&1; end=$(seconds)
    best=$(python3 -c "print(f'{min(float(\"${best:-1e9}\"), $end - $start):.3f}')")
  done
  echo "$best"
}
mean_wall() {  # timings.csv -> mean simulation wall time per case [s]
  python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print(f'{sum(float(x[\"wall_time\"]) for x in r)/len(r):.5f}')" "$1"
}

repeats=5
if [ "$large" = 1 ]; then
  for cases in ${FORMATION_BENCH_LARGE_CASES:-10000 100000}; do
    cat > "$work/large$cases.yaml" <<SWEEP
name: large$cases
scene: $scene
set: {time.duration: 1}
random:
  samples: $cases
  seed: 1
  draw:
    leader.start.x: {uniform: [3.5, 4.5]}
SWEEP
    # Shard 1/2 runs half the cases and does not collect: the runner's own peak memory.
    start=$(seconds)
    /usr/bin/time -f "%M" -o "$work/rss$cases" "$formation" sweep "$work/large$cases.yaml" --jobs 2 -q \
      --shard 1/2 --out "$work/large$cases"
    "$formation" sweep "$work/large$cases.yaml" --jobs 2 -q --shard 2/2 --out "$work/large$cases"
    end=$(seconds)
    rm -f "$work/large$cases/results.csv"
    collect_start=$(seconds)
    /usr/bin/time -f "%M" -o "$work/collect_rss$cases" "$formation" collect "$work/large$cases" 2>/dev/null
    collect_end=$(seconds)
    python3 -c "print(f'| {$cases} ideal cases of 1 s, --jobs 2, two shards | {$end - $start:.1f} s | runner peak RSS {int(open(\"$work/rss$cases\").read()) / 1024:.1f} MB | collect {$collect_end - $collect_start:.2f} s (< 10 s), peak RSS {int(open(\"$work/collect_rss$cases\").read()) / 1024:.1f} MB |')"
    rm -rf "$work/large$cases"
  done
  exit 0
fi
write_sweep ideal200 ideal 200
write_sweep bullet20 bullet 20
jobs1=$(timed "$work/i1" "$formation" sweep "$work/ideal200.yaml" --jobs 1 -q --out "$work/i1")
jobs2=$(timed "$work/i2" "$formation" sweep "$work/ideal200.yaml" --jobs 2 -q --out "$work/i2")
simulate=$(mean_wall "$work/i1/timings.csv")
# The overhead from one process, both sides measured together: a sweep case through the
# runner's own path (RunSweepCase) against RunScene in memory, medians of 5.
"$build/sweep_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$work/sweep_bench.json" 2>/dev/null
median() { python3 -c "import json,sys; print(next(b['real_time'] / 1e3 for b in json.load(open(sys.argv[1]))['benchmarks'] if b['name'] == sys.argv[2]))" "$work/sweep_bench.json" "$1_median"; }
in_process=$(median 'BM_RunSceneInMemory/real_time/threads:1')
sweep_case=$(median 'BM_SweepCase/real_time/threads:1')
sweep_case2=$(median 'BM_SweepCase/real_time/threads:2')
rm -rf /tmp/sweep_bench
processes=$(timed "$work/p" bash -c "for i in \$(seq 200); do '$formation' run '$scene' --duration 10 -q --force --out '$work/p' || exit 1; done")
bullet1=$(timed "$work/b1" "$formation" sweep "$work/bullet20.yaml" --jobs 1 -q --out "$work/b1")
bullet2=$(timed "$work/b2" "$formation" sweep "$work/bullet20.yaml" --jobs 2 -q --out "$work/b2")
cmp -s "$work/i1/results.csv" "$work/i2/results.csv" || { echo "bench_sweep: jobs 1 and 2 differ" >&2; exit 1; }

python3 - "$jobs1" "$jobs2" "$simulate" "$processes" "$bullet1" "$bullet2" "$in_process" "$sweep_case" "$sweep_case2" <<'PY'
import sys
jobs1, jobs2, simulate, processes, bullet1, bullet2, in_process, sweep_case, sweep_case2 = map(float, sys.argv[1:])
overhead = sweep_case - in_process
print(f"| measurement | value | target |")
print(f"| --- | --- | --- |")
print(f"| 200 ideal cases (10 s paper scene), sweep --jobs 1 | {jobs1:.2f} s | |")
print(f"| same, 200 `formation run` processes | {processes:.2f} s | |")
print(f"| processes / sweep --jobs 1 | {processes / jobs1:.2f}x | >= 1.5x |")
print(f"| simulation wall per case (timings.csv, the step loop) | {simulate * 1e3:.2f} ms | |")
print(f"| RunScene of a case in memory (sweep_bench: build plant + simulate) | {in_process * 1e3:.2f} ms | |")
print(f"| the same case through the runner (sweep_bench: RunSweepCase) | {sweep_case * 1e3:.2f} ms | |")
print(f"| runner overhead per case (the difference) | {overhead * 1e3:.2f} ms | < 2 ms |")
print(f"| RunSweepCase on 2 threads (sweep_bench) | {sweep_case2 * 1e3:.2f} ms per case ({sweep_case / sweep_case2:.2f}x) | |")
print(f"| 200 ideal cases, --jobs 2 | {jobs2:.2f} s ({jobs1 / jobs2:.2f}x of --jobs 1) | >= 1.8x |")
print(f"| 20 bullet cases, --jobs 1 / --jobs 2 | {bullet1:.2f} s / {bullet2:.2f} s ({bullet1 / bullet2:.2f}x) | >= 1.8x |")
PY
