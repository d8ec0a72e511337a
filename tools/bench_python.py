#!/usr/bin/python3
"""The Python package's cost over the C++ run API, as a table for tools/BENCHMARKS.md:
formation.run of the paper scene in memory against the same run through the run API in C++
(BM_RunApiPaperInMemory of build/ideal_bench), and turning a 10^6-row trajectory into a
DataFrame.

    tools/bench_python.py          # after tools/setup.sh
"""
import concurrent.futures
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import formation  # noqa: E402

PAPER = os.path.join(ROOT, "scenes", "paper_square.yaml")


def median_seconds(call, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    bench = subprocess.run([os.path.join(ROOT, "build", "ideal_bench"),
                            "--benchmark_filter=BM_RunApiPaperInMemory", "--benchmark_format=json",
                            "--benchmark_repetitions=15", "--benchmark_min_time=0.05"],
                           capture_output=True, text=True, check=True)
    runs = [b["real_time"] for b in json.loads(bench.stdout)["benchmarks"]
            if b.get("run_type") == "iteration"]
    cpp = statistics.median(runs) / 1e3
    scene = formation.load_scene(PAPER)
    formation.run(scene).trajectory  # warm up
    python = median_seconds(lambda: formation.run(scene), 15)
    python_frame = median_seconds(lambda: formation.run(scene).trajectory, 15)

    # The GIL is released during runs: four runs on as many threads as cores.
    four = [scene.with_set({"controller.k": k}) for k in (2, 3, 4, 5)]
    one_by_one = median_seconds(lambda: [formation.run(s) for s in four], 3)
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        threaded = median_seconds(lambda: list(pool.map(formation.run, four)), 3)

    big = formation.run(scene.with_set({"time.duration": 250, "time.log_every": 0.001}))
    rows = len(big._columns["t"])
    convert = []
    for _ in range(5):
        big._trajectory = None
        start = time.perf_counter()
        frame = big.trajectory
        convert.append(time.perf_counter() - start)
    assert len(frame) == rows

    # Ctrl-C: SIGINT to this process 1 s into a long run, to the KeyboardInterrupt.
    latency = {}
    for backend in ("ideal", "bullet"):
        sent = []

        def interrupt():
            time.sleep(1.0)
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=interrupt).start()
        try:
            formation.run(scene.with_set({"time.duration": 100000}), backend=backend, logs=False)
        except KeyboardInterrupt:
            latency[backend] = time.perf_counter() - sent[0]

    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                if l.startswith("model name")), "?")
    print(f"Machine: {cpu}, {os.cpu_count()} cores")
    print()
    print("| paper scene, 60 s, ideal, in memory | wall (median of 15) | against C++ |")
    print("|---|---:|---:|")
    print(f"| C++ run API (`RunScene`, columns collected) | {cpp * 1e3:.1f} ms | 1.00x |")
    print(f"| `formation.run(scene)` | {python * 1e3:.1f} ms | {python / cpp:.2f}x |")
    print(f"| `formation.run(scene).trajectory` (and the DataFrame) | {python_frame * 1e3:.1f} ms "
          f"| {python_frame / cpp:.2f}x |")
    print(f"| four runs one after another | {one_by_one * 1e3:.1f} ms | |")
    print(f"| the same four on {os.cpu_count()} threads (ThreadPoolExecutor) | {threaded * 1e3:.1f} ms "
          f"| {one_by_one / threaded:.2f}x faster |")
    for backend, seconds in latency.items():
        print(f"| Ctrl-C during a long {backend} run: SIGINT to KeyboardInterrupt | "
              f"{seconds * 1e3:.1f} ms | |")
    print()
    print("| conversion | wall (median of 5) |")
    print("|---|---:|")
    print(f"| `run.trajectory`: the DataFrame of a {rows:,}-row trajectory | "
          f"{statistics.median(convert) * 1e3:.1f} ms |")


if __name__ == "__main__":
    main()
