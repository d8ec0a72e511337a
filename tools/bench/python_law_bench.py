"""What a law written in Python costs against the same law built in C++ (a plug-in), on the
ideal backend: the overhead per call (a 1-robot level) and per robot (a 1000-robot level), and
the kanayama baseline in NumPy against the built-in one. Prints a markdown table; run by
tools/bench.sh (PYTHONPATH=build/python).
    python3 tools/bench/python_law_bench.py BUILD_DIR"""
import os
import statistics
import sys
import time

import formation

build = sys.argv[1] if len(sys.argv) > 1 else "build"
source = os.path.join(os.path.dirname(__file__), "..", "..")
sys.path.insert(0, os.path.join(source, "examples", "python_law"))
from kanayama_law import KanayamaLaw  # noqa: E402

HOLD_PLUGIN = os.path.join(build, "libbench_hold_law.so")
DURATION, DT = 2.0, 0.001
STEPS = int(round(DURATION / DT)) + 1


class Hold:
    """Keeps each robot's speed and heading (as tools/bench/hold_law.cc)."""

    def compute(self, t, level):
        return level.v, level.theta


def scene(followers, law):
    # Every robot on `law`: two calls per step (the leader's level and the followers').
    return {"name": "python-law-bench", "time": {"duration": DURATION, "dt": DT, "log_every": 1},
            "controller": {"law": law},
            "leader": {"name": "leader", "start": {"x": 0, "y": 0, "v": 0.5, "theta": 0},
                       "path": {"x": "t/2", "y": "0"}},
            "followers": [{"name": f"f{i}", "distance": 1 + i % 7, "angle": 0.1 * (i % 13),
                           "start": {"x": -1 - i % 7, "y": 0.1 * i, "v": 0.2, "theta": 0}}
                          for i in range(followers)]}


def best_wall(scene_dict, laws=None, repeats=7):
    loaded = formation.load_scene(scene_dict, laws=laws, plugins=[HOLD_PLUGIN])
    walls = []
    for _ in range(repeats):
        start = time.perf_counter()
        run = formation.run(loaded, logs=False, laws=laws)
        walls.append(time.perf_counter() - start)
        assert run.status == "ok", run.message
    return min(walls), statistics.median(walls)


def main():
    calls = 2 * STEPS
    rows = {}
    for followers in (1, 1000):
        cpp = best_wall(scene(followers, "hold_cpp"))
        python = best_wall(scene(followers, "py_hold"), {"py_hold": Hold()})
        rows[followers] = (cpp, python)
    per_call = (rows[1][1][0] - rows[1][0][0]) / calls
    per_robot = ((rows[1000][1][0] - rows[1000][0][0]) / calls - per_call) / 999
    print("| law (every robot; 2 s at dt 1 ms, 2 calls per step) | robots | C++ plug-in | Python | "
          "Python overhead |")
    print("|---|---:|---:|---:|---:|")
    for followers, (cpp, python) in rows.items():
        extra = (python[0] - cpp[0]) / calls * 1e6
        print(f"| hold (keep V and θ) | 1 + {followers} | {cpp[0] * 1e3:.1f} ms | "
              f"{python[0] * 1e3:.1f} ms | {extra:.1f} µs per call |")
    built_in = best_wall(scene(1000, "kanayama"), repeats=3)
    numpy_law = best_wall(scene(1000, "py_kanayama"), {"py_kanayama": KanayamaLaw()}, repeats=3)
    print(f"| kanayama: built in / NumPy (examples/python_law) | 1 + 1000 | {built_in[0] * 1e3:.0f} ms "
          f"(built in) | {numpy_law[0] * 1e3:.0f} ms | {(numpy_law[0] - built_in[0]) / calls * 1e6:.0f} "
          f"µs per call |")
    print()
    print(f"Python law overhead: {per_call * 1e6:.2f} µs per call + {per_robot * 1e6:.3f} µs per "
          f"robot (minimum of 7 runs each; the issue's bound: 10 µs + 0.1 µs per robot).")


if __name__ == "__main__":
    main()
