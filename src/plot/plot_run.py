#!/usr/bin/python3
"""Figures of one run directory, like the paper's Figs. 3-7, drawn from trajectory.csv.

Usage: plot_run.py RUN_DIR   (normally through `formation plot RUN_DIR`)

Writes into RUN_DIR:
  trajectories.png         paths, the leader's desired path, the formation at a few instants (Fig. 3)
  formation_distances.png  measured distance to the followed robot, desired value dashed (Fig. 4)
  formation_angles.png     measured angle in the followed robot's frame, desired dashed (Fig. 5)
  speed_commands.png       Vc of every robot (Fig. 6)
  heading_commands.png     θc of every robot (Fig. 7)
  tracking_errors.png      |e| = |p - p_ref| on a log scale, with the 0.05 m settling band
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SNAPSHOTS = 6  # instants at which the formation is drawn on the trajectory figure


def read_run(run_dir):
    """Columns per robot, in file order, plus the summary (desired distances and angles)."""
    robots = {}
    with open(os.path.join(run_dir, "trajectory.csv"), newline="") as handle:
        for row in csv.DictReader(handle):
            columns = robots.setdefault(row["robot"], {})
            for key, text in row.items():
                if key == "robot":
                    continue
                columns.setdefault(key, []).append(float(text) if text != "" else math.nan)
    summary_path = os.path.join(run_dir, "summary.json")
    summary = {}
    if os.path.exists(summary_path):
        with open(summary_path) as handle:
            summary = json.load(handle)
    return robots, summary


def hull(points):
    """Convex hull (monotone chain), counter-clockwise, closed."""
    points = sorted(set(points))
    if len(points) <= 2:
        return points + points[:1]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in points:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(points):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    ring = lower[:-1] + upper[:-1]
    return ring + ring[:1]


def title(summary, text):
    scene = summary.get("scene", "")
    backend = summary.get("backend", "")
    return f"{text}\n{scene} [{backend}]" if scene else text


def save(figure, run_dir, name):
    path = os.path.join(run_dir, name)
    figure.tight_layout()
    figure.savefig(path + ".tmp.png", dpi=120)
    os.replace(path + ".tmp.png", path)
    plt.close(figure)
    print(path)


def plot_trajectories(run_dir, robots, summary):
    figure, axes = plt.subplots(figsize=(7.5, 7.5))
    names = list(robots)
    leader = names[0]
    colours = {name: f"C{i % 10}" for i, name in enumerate(names)}
    axes.plot(robots[leader]["x_ref"], robots[leader]["y_ref"], "k--", lw=1, label="leader path")
    for name in names:
        columns = robots[name]
        axes.plot(columns["x"], columns["y"], color=colours[name], lw=1.2, label=name)
        axes.plot(columns["x"][0], columns["y"][0], "o", color=colours[name], ms=5, mfc="none")
    samples = len(robots[leader]["t"])
    for j in range(SNAPSHOTS):
        k = round(j * (samples - 1) / (SNAPSHOTS - 1))
        ring = hull([(robots[n]["x"][k], robots[n]["y"][k]) for n in names])
        axes.plot([p[0] for p in ring], [p[1] for p in ring], color="0.4", lw=0.8)
        for name in names:
            columns = robots[name]
            heading = columns["theta"][k]
            axes.plot(columns["x"][k], columns["y"][k], marker=(3, 0, math.degrees(heading) - 90),
                      color=colours[name], ms=9 if name == leader else 7)
        t = robots[leader]["t"][k]
        axes.annotate(f"t={t:g}s", (robots[leader]["x"][k], robots[leader]["y"][k]),
                      textcoords="offset points", xytext=(6, 6), fontsize=8, color="0.3")
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.grid(True, lw=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title(summary, "Trajectories; formation (grey) at evenly spaced instants"))
    save(figure, run_dir, "trajectories.png")


def desired(summary, name, key):
    for robot in summary.get("robots", []):
        if robot.get("name") == name:
            return robot.get(key)
    return None


def plot_formation(run_dir, robots, summary, key, unit, filename, label):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for i, name in enumerate(list(robots)[1:], start=1):
        columns = robots[name]
        values = list(columns[key])
        if key == "angle":
            # The measured angle lives in (-pi, pi]: break the line where it wraps.
            for j in range(1, len(values)):
                if abs(values[j] - values[j - 1]) > math.pi:
                    values[j - 1] = math.nan
        axes.plot(columns["t"], values, color=f"C{i % 10}", lw=1.2, label=name)
        target = desired(summary, name, key)
        if target is not None:
            axes.axhline(target, color=f"C{i % 10}", ls="--", lw=1)
    axes.set_xlabel("t [s]")
    axes.set_ylabel(f"{label} [{unit}]")
    axes.grid(True, lw=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title(summary, f"Formation {label} to the followed robot (desired dashed)"))
    save(figure, run_dir, filename)


def robust_limits(series):
    """y-limits that keep the bulk of the data readable when a transient dwarfs it."""
    values = sorted(v for s in series for v in s if not math.isnan(v))
    if not values:
        return None
    low, high = values[int(0.01 * (len(values) - 1))], values[int(0.99 * (len(values) - 1))]
    span = max(high - low, 1e-9)
    low, high = low - 0.3 * span, high + 0.3 * span
    if values[0] >= low and values[-1] <= high:
        return None
    return low, high, values[0], values[-1]


def plot_commands(run_dir, robots, summary, key, unit, filename, label):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for i, name in enumerate(robots):
        columns = robots[name]
        axes.plot(columns["t"], columns[key], color=f"C{i % 10}", lw=1, label=name)
    text = f"{label} commands"
    limits = robust_limits([robots[name][key] for name in robots])
    if limits:
        axes.set_ylim(limits[0], limits[1])
        text += f" (axis clipped; full range {limits[2]:.3g} to {limits[3]:.3g} {unit})"
    axes.set_xlabel("t [s]")
    axes.set_ylabel(f"{label} [{unit}]")
    axes.grid(True, lw=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title(summary, text))
    save(figure, run_dir, filename)


def plot_errors(run_dir, robots, summary):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for i, name in enumerate(robots):
        columns = robots[name]
        error = [max(math.hypot(ex, ey), 1e-12) for ex, ey in zip(columns["e_x"], columns["e_y"])]
        axes.semilogy(columns["t"], error, color=f"C{i % 10}", lw=1, label=name)
    axes.axhline(0.05, color="k", ls=":", lw=1, label="0.05 m")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("|e| [m]")
    axes.grid(True, which="both", lw=0.3)
    axes.legend(loc="best", fontsize=8)
    axes.set_title(title(summary, "Tracking error |p - p_ref|"))
    save(figure, run_dir, "tracking_errors.png")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run_dir = sys.argv[1]
    robots, summary = read_run(run_dir)
    if not robots:
        sys.exit(f"{run_dir}/trajectory.csv holds no samples")
    plot_trajectories(run_dir, robots, summary)
    plot_formation(run_dir, robots, summary, "distance", "m", "formation_distances.png",
                   "distance")
    plot_formation(run_dir, robots, summary, "angle", "rad", "formation_angles.png", "angle")
    plot_commands(run_dir, robots, summary, "v_cmd", "m/s", "speed_commands.png", "Speed")
    plot_commands(run_dir, robots, summary, "theta_cmd", "rad", "heading_commands.png",
                  "Heading")
    plot_errors(run_dir, robots, summary)


if __name__ == "__main__":
    main()
