#!/usr/bin/env bash
# The report's 3-D replay in headless Chromium (numbers for tools/BENCHMARKS.md). Prints a
# table, one row per page:
#   - the paper scene (60 s, ideal), the page `tools/run_paper.sh` writes;
#   - a 100-robot lattice, 60 s, compared on ideal and Bullet (the issue's crowd);
#   - a 1000-robot lattice, 60 s, on ideal, logged every 0.1 s (every 0.01 s would make a 1 GB
#     log whose figures take minutes).
# Each row: the page's size, how long Chromium took to open it (navigation to the replay's
# first picture, DevTools' clock), and the frames per second it draws while playing at 1x for
# 5 s, median of 3 openings (tests/report/replay_check.py --measure). Chromium draws WebGL with
# SwiftShader here (no GPU; not measured with one).
#   tools/bench_replay.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
formation=$build/formation
[ -x "$formation" ] || { echo "bench_replay: $formation is missing; run tools/setup.sh" >&2; exit 1; }
command -v chromium >/dev/null || { echo "bench_replay: chromium is not installed" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

lattice() {  # followers duration log_every: the benchmarks' lattice (tools/bench/lattice_scene.h)
  /usr/bin/python3 - "$1" "$2" "$3" <<'PYTHON'
import math, sys
followers, duration, log = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
print(f"name: lattice-{followers + 1}\ntime: {{duration: {duration}, dt: 0.01, log_every: {log}}}\n"
      "controller: {v_max: 3.0, omega_max: 20.0}\n"
      "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: \"0.5*t\", y: \"0\"}}\n"
      "followers:")
for i in range(followers):
    back, side = 1.2 * (1 + i // 32), 1.2 * (i % 32 - 16)
    print(f"  - {{name: f{i}, distance: {math.hypot(back, side)!r}, angle: {math.atan2(-side, back)!r}, "
          f"start: {{x: {-back!r}, y: {side!r}, v: 0.5, theta: 0}}}}")
PYTHON
}

echo "making the pages (the 1000-robot one's figures take a minute or two)..." >&2
"$formation" run scenes/paper_square.yaml -q --out "$work/paper" --report
lattice 99 60 0.01 > "$work/l100.yaml"
"$formation" compare "$work/l100.yaml" --backends ideal,bullet -q --out "$work/l100"
"$formation" report -q "$work/l100"
lattice 999 60 0.1 > "$work/l1000.yaml"
"$formation" run "$work/l1000.yaml" -q --out "$work/l1000" --report

echo
echo "| page | robots | backends | page size | opens in | frames/s at 1x (median of 3) | stored samples |"
echo "|---|---:|---|---:|---:|---:|---|"
for row in "paper:4:ideal" "l100:100:bullet, ideal" "l1000:1000:ideal"; do
  IFS=: read -r name robots backends <<<"$row"
  /usr/bin/python3 - "$work/$name/report.html" "$work/$name/shot" "$name" "$robots" "$backends" <<'PYTHON'
import json, statistics, subprocess, sys
page, prefix, name, robots, backends = sys.argv[1:]
runs = []
for _ in range(3):
    out = subprocess.run(["/usr/bin/python3", "tests/report/replay_check.py", page, prefix,
                          "--measure", "5"], capture_output=True, text=True).stdout
    runs.append(json.loads(out))
facts = [r["facts"] for r in runs]
failed = [k for r in runs for k, ok in r["checks"].items() if not ok]
opens = statistics.median(f["open_seconds"] for f in facts)
fps = statistics.median(f["fps"] for f in facts)
f = facts[0]
stored = "every logged" if f["stride"] == 1 else f"1 logged in {f['stride']}"
print(f"| {name} | {robots} | {backends} | {f['page_bytes'] / 1e6:.1f} MB | {opens:.2f} s | "
      f"{fps:.1f} | {stored} ({f['samples']}){' FAILED: ' + ', '.join(sorted(set(failed))) if failed else ''} |")
PYTHON
done
