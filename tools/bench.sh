#!/usr/bin/env bash
# Runs every benchmark and prints one table (markdown), as recorded in tools/BENCHMARKS.md.
#   tools/bench.sh            # builds first if needed (tools/setup.sh)
# The numbers are for one core: the simulation is single-threaded; the CSV writer thread
# runs beside it only when logging is on.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null
json=$(mktemp)
bullet_json=$(mktemp)
build/ideal_bench --benchmark_format=json --benchmark_min_time=1 >"$json" 2>/dev/null
# Three runs of each Bullet row, the median kept: on a shared VM single runs vary by ±30 %.
build/bullet_bench --benchmark_format=json --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true >"$bullet_json" 2>/dev/null
/usr/bin/python3 - "$json" "$bullet_json" <<'PY'
import json, os, platform, statistics, subprocess, sys, tempfile, time
data = json.load(open(sys.argv[1]))
bullet = json.load(open(sys.argv[2]))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
print(f"Machine: {cpu}, {os.cpu_count()} cores; {platform.platform()}")
print()
print("| benchmark | robots (leader + followers) | logging | robot-steps/s | wall per run |")
print("|---|---:|---|---:|---:|")
for b in data["benchmarks"]:
    if b["name"].startswith("BM_IdealRobotSteps"):
        log = "on" if "log:1" in b["name"] else "off"
        print(f"| ideal backend | 1 + {int(b['robots']) - 1} | {log} | {b['robot_steps_per_s'] / 1e6:.1f} M | {b['real_time']:.1f} ms |")
perception = {int(b["name"].split("perception:")[1].split("/")[0]): b for b in data["benchmarks"]
              if b["name"].startswith("BM_IdealPerception")}
for b in data["benchmarks"]:
    if b["name"].startswith("BM_PaperScene"):
        print(f"| paper scene, in process (load, 60 s, CSV) | 4 | on | {60000 * 4 / b['real_time'] * 1e3 / 1e6:.1f} M | {b['real_time']:.1f} ms |")
# The whole user command, process start to exit, median of 15.
out = tempfile.mkdtemp()
times = []
for _ in range(15):
    start = time.perf_counter()
    subprocess.run(["build/formation", "run", "scenes/paper_square.yaml", "--out", out, "--force", "-q"], check=True)
    times.append(time.perf_counter() - start)
summary = json.load(open(os.path.join(out, "timing.json")))
print(f"| `formation run scenes/paper_square.yaml` (whole process, median of 15) | 4 | on | | {statistics.median(times) * 1e3:.1f} ms |")
print()
print("| start-up of a 10 000-robot scene (1 + 9 999, dt 1 ms), one core | wall |")
print("|---|---:|")
parts = {0: "file to first step: all of the below", 1: "read and check the scene (yaml-cpp, libyaml's count)",
         2: "write the resolved scene.yaml", 3: "build the law and the ideal plant"}
for b in data["benchmarks"]:
    if b["name"].startswith("BM_StartUp"):
        print(f"| {parts[int(b['part'])]} | {b['real_time']:.0f} ms |")
# The whole process on the same scene, run for 2 s: start-up against the run on 1 and 2 threads.
for threads in (1, 2):
    walls = []
    for _ in range(3):
        start = time.perf_counter()
        subprocess.run(["build/formation", "run", "/tmp/formation_bench_startup_10k.yaml", "--out", out,
                        "--force", "-q", "--threads", str(threads)], check=True)
        walls.append(time.perf_counter() - start)
    run_wall = json.load(open(os.path.join(out, "timing.json")))["wall_time"]
    print(f"| `formation run` of it for 2 s on {threads} thread{'s' if threads > 1 else ''} (whole process, median of 3; "
          f"the run itself {run_wall:.2f} s) | {statistics.median(walls) * 1e3:.0f} ms |")
print()
print("| ideal backend, 1 + 100 robots, 20 s, logging off | per robot-step | against all ideal |")
print("|---|---:|---:|")
labels = ["exact sensors, ideal links", "`communication: {period: 0.02, delay: 0.05, loss: 0.1}`",
          "and `sensing: {position: 0.01, heading: 0.005, speed: 0.02, heading_rate: 0.01}`"]
for mode, label in enumerate(labels):
    if mode in perception:
        ns = 1e9 / perception[mode]["robot_steps_per_s"]
        base = 1e9 / perception[0]["robot_steps_per_s"]
        print(f"| {label} | {ns:.0f} ns | {ns / base:.2f}x |")
print()
print("| ideal backend on threads (`--threads`), logging off | robots | threads | robot-steps/s | against one thread |")
print("|---|---:|---:|---:|---:|")
threaded = {(int(b["robots"]), int(b["threads"])): b for b in data["benchmarks"] if b["name"].startswith("BM_IdealThreads")}
for (robots, threads), b in sorted(threaded.items()):
    one = threaded.get((robots, 1))
    ratio = b["robot_steps_per_s"] / one["robot_steps_per_s"] if one else float("nan")
    print(f"| wide formation | {robots} | {threads} | {b['robot_steps_per_s'] / 1e6:.1f} M | {ratio:.2f}x |")
print()
print(f"Paper scene: 60 s simulated, dt = 1 ms, 60 000 steps; real-time factor of the simulation alone {summary['real_time_factor']:.0f}x.")
print()
print("| physics backend (median of 3) | engine | robots | physics steps per simulated second | worlds | threads | real-time factor | against one world, one thread | against Bullet |")
print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
medians = [b for b in bullet["benchmarks"] if b.get("aggregate_name") == "median"]
rates = [b for b in medians if b["name"].startswith("BM_BulletLatticeRate")]
engines = [b for b in medians if b["name"].startswith("BM_EngineRobotStep")]
medians = [b for b in medians if not b["name"].startswith(("BM_BulletLatticeRate", "BM_EngineRobotStep"))]
one_world, on_bullet = {}, {}
for b in medians:
    what = "paper_square_limited (first 10 s)" if "Paper" in b["name"] else "lattice formation, straight path"
    engine = {"engine:0/": "bullet", "engine:1/": "ode", "engine:2/": "mujoco"}[b["name"].split("/")[1] + "/"]
    key = (what, engine, int(b["robots"]))
    if "worlds:1/" in b["name"]:
        one_world[key] = b["real_time_factor"]
    row = (what, int(b["robots"]), b["threads"], "worlds:1/" in b["name"])
    if engine == "bullet":
        on_bullet[row] = b["real_time_factor"]
    ratio = b["real_time_factor"] / one_world[key] if key in one_world else float("nan")
    against = b["real_time_factor"] / on_bullet[row] if row in on_bullet else float("nan")
    print(f"| {what} | {engine} | {int(b['robots'])} | {b['physics_hz']:.0f} | {b['worlds']:.0f} | {b['threads']:.0f} | "
          f"{b['real_time_factor']:.2f}x | {ratio:.2f}x | {against:.2f}x |")
print()
print("| Bullet backend, lattice formation (median of 3) | robots | physics Hz | solver iterations | worlds | threads | real-time factor |")
print("|---|---:|---:|---:|---:|---:|---:|")
for b in rates:
    print(f"| physics rate and iterations | {int(b['robots'])} | {b['physics_hz']:.0f} | {b['solver_iterations']:.0f} | "
          f"{b['worlds']:.0f} | {b['threads']:.0f} | {b['real_time_factor']:.2f}x |")
print()
print("| one robot's physics step, 1000 Hz, S-curve (median of 3) | per robot-step |")
print("|---|---:|")
for b in engines:
    engine = {"engine:0": "Bullet multibody and tracker", "engine:1": "ODE `dWorldStep` and tracker",
              "engine:2": "MuJoCo, Newton, and tracker",
              "engine:3": "ODE, `dWorldStep`, replaying Bullet's wheel targets"}[b["name"].split("/")[1]]
    print(f"| {engine} | {b['us_per_robot_step']:.1f} µs |")
# Where a Bullet run's time goes, from the summary of the whole limited paper scene.
subprocess.run(["build/formation", "run", "scenes/paper_square_limited.yaml", "--backend", "bullet",
                "--out", out, "--force", "-q"], check=True)
s = json.load(open(os.path.join(out, "timing.json")))
physics, tracker = s["wall_time_physics"], s["wall_time_tracker"]
rest = s["wall_time"] - physics - tracker
print()
print(f"paper_square_limited under Bullet, 60 s: wall {s['wall_time']:.2f} s ({s['real_time_factor']:.1f}x real time): "
      f"physics {100 * physics / s['wall_time']:.1f} %, tracker and measurement {100 * tracker / s['wall_time']:.1f} %, "
      f"formation layer, logging and the rest {100 * rest / s['wall_time']:.1f} %.")
# Frames: the paper scene's 60 s at 30 fps, 1280x720, 4x MSAA, from its run directory.
subprocess.run(["build/formation", "run", "scenes/paper_square.yaml", "--out", out, "--force", "-q"], check=True)
frames = tempfile.mkdtemp()
print()
print("Frames, paper scene 60 s at 30 fps (1801 frames), 1280x720, 4x MSAA, `formation render` end to end:")
print()
print("| GL context (`--gl`) | wall | frames/s | render ms/frame | encode ms/frame (encoder threads) |")
print("|---|---:|---:|---:|---:|")
for gl in ["osmesa", "egl"]:
    start = time.perf_counter()
    subprocess.run(["build/formation", "render", out, "--out", frames + "_" + gl, "--gl", gl, "-q"], check=True)
    wall = time.perf_counter() - start
    t = json.load(open(os.path.join(frames + "_" + gl, "timing.json")))
    print(f"| {gl} | {wall:.1f} s | {t['frames'] / wall:.1f} | {t['render_ms_per_frame']:.1f} | {t['encode_ms_per_frame']:.1f} |")
# The paper scene's end-to-end commands, wall time of one run each.
print()
print("| paper scene, whole command | wall |")
print("|---|---:|")
for label, args in [
        ("`formation run scenes/paper_square.yaml`", ["run", "scenes/paper_square.yaml", "--out", out, "--force", "-q"]),
        ("`formation compare scenes/paper_square.yaml` (ideal + bullet)", ["compare", "scenes/paper_square.yaml", "--out", out + "_compare", "--force", "-q"]),
        ("`formation run scenes/paper_square.yaml --frames DIR` (1801 frames)", ["run", "scenes/paper_square.yaml", "--out", out, "--force", "-q", "--frames", frames + "_run"])]:
    start = time.perf_counter()
    subprocess.run(["build/formation"] + args, check=True)
    print(f"| {label} | {time.perf_counter() - start:.2f} s |")
PY
rm -f "$json" "$bullet_json"
echo
# Real robots outside the step loop (issue 27): reading a model, a scene's lag check, identify.
echo "| real robots (robot_model_bench) | wall | CPU |"
echo "|---|---:|---:|"
build/robot_model_bench --benchmark_format=json 2>/dev/null | /usr/bin/python3 -c '
import json, sys
for b in json.load(sys.stdin)["benchmarks"]:
    name = b["name"]
    engine = "ODE" if "engine:1" in name else "Bullet"
    if name.startswith("BM_LoadRobotModel"):
        what = "read the model " + b.get("label", "")
    elif name.startswith("BM_SceneLagCheck"):
        what = "a scene lag check, paper scene, " + engine
    else:
        what = "`formation identify` of the Burger, " + engine
    print("| %s | %.3g ms | %.3g ms |" % (what, b["real_time"], b["cpu_time"]))'
echo
# A Python law against the same law as a C++ plug-in (issue 25).
PYTHONPATH=build/python /usr/bin/python3 tools/bench/python_law_bench.py build
echo
# Merge keys on a hostile probe's input (issue 33): the cost grows with the merged document.
/usr/bin/python3 tools/bench/merge_chain.py build
