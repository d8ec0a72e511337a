#!/usr/bin/env python3
"""A table row of tools/bench.sh: `formation validate` of N bases, each merging the one before
(`x-m{i}: &m{i} {<<: *m{i-1}, k{i}: 1}`), a hostile probe's input whose merged document holds
N^2/2 entries: wall time and peak memory of the whole process (/usr/bin/time).
  tools/bench/merge_chain.py BUILD_DIR"""
import os
import subprocess
import sys
import tempfile

build = sys.argv[1] if len(sys.argv) > 1 else "build"
print("| merge keys, `formation validate` of N chained bases | file | wall | peak memory |")
print("|---|---:|---:|---:|")
with tempfile.TemporaryDirectory() as folder:
    for n in (500, 1000, 2000, 4000):
        lines = ["name: merged-chain", "x-m0: &m0 {k0: 1}"]
        lines += [f"x-m{i}: &m{i} {{<<: *m{i - 1}, k{i}: 1}}" for i in range(1, n)]
        lines += ["time: {duration: 1.0, dt: 0.01, log_every: 0.01}",
                  "leader: {name: l, start: {x: 0, y: 0}, path: {x: t, y: '0'}}",
                  "followers:", "  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}}"]
        path = os.path.join(folder, f"chain{n}.yaml")
        with open(path, "w") as file:
            file.write("\n".join(lines) + "\n")
        timing = subprocess.run(["/usr/bin/time", "-f", "%e %M", os.path.join(build, "formation"),
                                 "validate", path], capture_output=True, text=True)
        wall, kilobytes = timing.stderr.strip().splitlines()[-1].split()
        print(f"| N = {n} | {os.path.getsize(path) / 1000:.0f} KB | {float(wall):.2f} s | "
              f"{int(kilobytes) / 1000:.0f} MB |")
