#!/usr/bin/env bash
# The Bullet benchmark rows of this checkout side by side with another commit's, in one run:
#
#   tools/bench_against.sh COMMIT [ROUNDS]      (default 3 rounds)
#
# Builds COMMIT's bullet_bench in a temporary git worktree (Release, a few minutes on 2 cores),
# then runs the two binaries in turn, ROUNDS times, so that both see the same state of a noisy
# machine, and prints the median real-time factor of every row both have, with the ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 1 || $1 == -h || $1 == --help ]]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  [[ $# -lt 1 ]] && exit 1 || exit 0
fi
commit=$(git rev-parse --verify "$1^{commit}")
rounds=${2:-3}
tools/setup.sh >/dev/null
other=$(mktemp -d)
trap 'git worktree remove --force "$other" >/dev/null 2>&1 || rm -rf "$other"' EXIT
git worktree add --detach "$other" "$commit" >/dev/null
echo "building bullet_bench at ${commit:0:7} in $other ..." >&2
cmake -S "$other" -B "$other/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$other/build" --target bullet_bench -j"$(nproc)" >/dev/null
cmake --build build --target bullet_bench -j"$(nproc)" >/dev/null
/usr/bin/python3 - "$other/build/bullet_bench" build/bullet_bench "$rounds" "${commit:0:7}" <<'PY'
import json, statistics, subprocess, sys
old, new, rounds, name = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
def rows(binary):
    out = subprocess.run([binary, "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    return {b["name"]: b for b in json.loads(out)["benchmarks"]}
runs = {"old": [], "new": []}
for r in range(rounds):
    for which, binary in (("old", old), ("new", new)):
        print(f"round {r + 1}/{rounds}: {which}", file=sys.stderr)
        runs[which].append(rows(binary))
common = [n for n in runs["new"][0] if n in runs["old"][0]]
print(f"| row | {name}: physics Hz | real-time factor | this checkout: physics Hz | real-time factor | ratio |")
print("|---|---:|---:|---:|---:|---:|")
for n in common:
    o = statistics.median(run[n]["real_time_factor"] for run in runs["old"])
    w = statistics.median(run[n]["real_time_factor"] for run in runs["new"])
    print(f"| {n.removesuffix('/iterations:1')} | {runs['old'][0][n]['physics_hz']:.0f} | {o:.2f}x | "
          f"{runs['new'][0][n]['physics_hz']:.0f} | {w:.2f}x | {w / o:.2f}x |")
PY
