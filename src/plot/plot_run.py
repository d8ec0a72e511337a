#!/usr/bin/python3
"""Figures of a run directory, like the paper's Figs. 3-7, drawn from trajectory.csv.

Usage: plot_run.py DIR   (normally through `formation plot DIR`)

DIR is a run directory (from `formation run`) or a comparison directory (from
`formation compare`, holding ideal/ and bullet/): a comparison draws both runs overlaid,
physics solid and ideal model dashed, and adds the deviation between them.

Writes into DIR:
  trajectories.png         paths, the leader's desired path, the formation at a few instants (Fig. 3)
  formation_distances.png  measured distance to the followed robot, desired value dashed (Fig. 4)
  formation_angles.png     measured angle in the followed robot's frame, desired dashed (Fig. 5)
  speed_commands.png       Vc of every robot (Fig. 6)
  heading_commands.png     θc of every robot (Fig. 7)
  tracking_errors.png      |e| = |p - p_ref| on a log scale, with the 0.05 m settling band
  deviation.png            (comparison only) |p_bullet - p_ideal| per robot
"""
import json
import math
import os
import sys

import matplotlib

from run_files import (TIME_AXIS_KEY, BadRunFile, comparison_backends, guarded, number, read_csv,
                       read_json)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SNAPSHOTS = 6  # instants at which the formation is drawn on the trajectory figure


def read_csv_by_robot(path):
    robots = {}
    for line, row in enumerate(read_csv(path), start=2):
        if "robot" not in row:
            raise BadRunFile(f"{path}:1: no robot column")
        columns = robots.setdefault(row["robot"], {})
        for key, text in row.items():
            if key != "robot":
                columns.setdefault(key, []).append(number(path, line, key, text))
    return robots


def read_run(run_dir, label, style):
    """One run: columns per robot in file order, its summary, and how to draw it."""
    robots = read_csv_by_robot(os.path.join(run_dir, "trajectory.csv"))
    summary = {}
    summary_path = os.path.join(run_dir, "summary.json")
    if os.path.exists(summary_path):
        summary = read_json(summary_path)
    return {"label": label, "robots": robots, "summary": summary, "style": style}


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


def title(runs, text):
    summary = runs[0]["summary"]
    scene = summary.get("scene", "")
    backends = " vs ".join(r["summary"].get("backend", r["label"]) for r in runs)
    return f"{text}\n{scene} [{backends}]" if scene else text


def save(figure, out_dir, name, time_axes=None):
    """Writes the figure; a figure over time carries where its time axis is (the axes' box in
    fractions of the image, from the top left, and its x limits in seconds) in a PNG text
    chunk, so that the report's time cursor and click-to-seek never disagree with the
    picture."""
    path = os.path.join(out_dir, name)
    figure.tight_layout()
    metadata = {}
    if time_axes is not None:
        box = time_axes.get_position()
        low, high = time_axes.get_xlim()
        metadata[TIME_AXIS_KEY] = json.dumps({"left": box.x0, "right": box.x1, "top": 1 - box.y1,
                                              "bottom": 1 - box.y0, "t0": low, "t1": high})
    figure.savefig(path + ".tmp.png", dpi=120, metadata=metadata)
    os.replace(path + ".tmp.png", path)
    plt.close(figure)
    print(path)


LEGEND_ENTRIES = 30  # more robots than this read better without a legend, and draw faster


def legend(axes, **options):
    """The legend, unless it would list more entries than a reader can match to lines (a
    lattice of a thousand robots): then a note saying why there is none."""
    entries = len(axes.get_legend_handles_labels()[1])
    if entries <= LEGEND_ENTRIES:
        axes.legend(loc="best", **options)
    else:
        axes.text(0.99, 0.01, f"{entries} lines: no legend (colours cycle over robots)",
                  transform=axes.transAxes, ha="right", va="bottom", fontsize=7, color="0.4")


def label(run, name, runs):
    return name if len(runs) == 1 else f"{name} ({run['label']})"


def plot_trajectories(out_dir, runs):
    figure, axes = plt.subplots(figsize=(7.5, 7.5))
    reversing_drawn = False
    names = list(runs[0]["robots"])
    leader = names[0]
    colours = {name: f"C{i % 10}" for i, name in enumerate(names)}
    first = runs[0]["robots"]
    axes.plot(first[leader]["x_ref"], first[leader]["y_ref"], "k--", lw=1, label="leader path")
    for run in runs:
        style = run["style"]
        robots = run["robots"]
        for name in names:
            columns = robots[name]
            axes.plot(columns["x"], columns["y"], color=colours[name], lw=1.2,
                      ls=style["ls"], alpha=style["alpha"], label=label(run, name, runs))
            axes.plot(columns["x"][0], columns["y"][0], "o", color=colours[name], ms=5, mfc="none")
            # Where the robot drove backwards (V < -1 cm/s, as summary.json counts it): a wide
            # pale band under its trace.
            backwards = [v < -0.01 for v in columns["v"]]
            if any(backwards):
                axes.plot([x if b else math.nan for x, b in zip(columns["x"], backwards)],
                          [y if b else math.nan for y, b in zip(columns["y"], backwards)],
                          color=colours[name], lw=6, alpha=0.18 * style["alpha"],
                          solid_capstyle="butt")
                reversing_drawn = True
        samples = len(robots[leader]["t"])
        for j in range(SNAPSHOTS):
            k = round(j * (samples - 1) / (SNAPSHOTS - 1))
            ring = hull([(robots[n]["x"][k], robots[n]["y"][k]) for n in names])
            axes.plot([p[0] for p in ring], [p[1] for p in ring], color="0.4", lw=0.8,
                      ls=style["ls"], alpha=style["alpha"])
            for name in names:
                columns = robots[name]
                axes.plot(columns["x"][k], columns["y"][k],
                          marker=(3, 0, math.degrees(columns["theta"][k]) - 90),
                          color=colours[name], ms=9 if name == leader else 7, alpha=style["alpha"])
            if run is runs[-1]:
                axes.annotate(f"t={robots[leader]['t'][k]:g}s",
                              (robots[leader]["x"][k], robots[leader]["y"][k]),
                              textcoords="offset points", xytext=(6, 6), fontsize=8, color="0.3")
    if reversing_drawn:
        axes.plot([], [], color="0.5", lw=6, alpha=0.3, label="driving backwards (V < 0)")
    axes.set_aspect("equal", adjustable="datalim")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.grid(True, lw=0.3)
    legend(axes, fontsize=7)
    axes.set_title(title(runs, "Trajectories; formation (grey) at evenly spaced instants"))
    save(figure, out_dir, "trajectories.png")


def desired(summary, name, key):
    for robot in summary.get("robots", []):
        if robot.get("name") == name:
            return robot.get(key)
    return None


def desired_series(run, name, key):
    """The desired distance or angle of follower `name` at every sample of `run`."""
    follows = desired(run["summary"], name, "follows")
    me, ahead = run["robots"][name], run["robots"][follows]
    values = []
    for x_ref, y_ref, x, y, theta in zip(me["x_ref"], me["y_ref"], ahead["x"], ahead["y"],
                                         ahead["theta"]):
        c, s = math.cos(theta), math.sin(theta)
        dx, dy = x - x_ref, y - y_ref
        rx, ry = c * dx + s * dy, -s * dx + c * dy
        values.append(math.hypot(rx, ry) if key == "distance" else math.atan2(ry, rx))
    return values


def plot_formation(out_dir, runs, key, unit, filename, text):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    names = list(runs[0]["robots"])[1:]
    for run in runs:
        for i, name in enumerate(names, start=1):
            columns = run["robots"][name]
            values = list(columns[key])
            if key == "angle":
                # The measured angle lives in (-pi, pi]: break the line where it wraps.
                for j in range(1, len(values)):
                    if abs(values[j] - values[j - 1]) > math.pi:
                        values[j - 1] = math.nan
            axes.plot(columns["t"], values, color=f"C{i % 10}", lw=1.2, ls=run["style"]["ls"],
                      alpha=run["style"]["alpha"], label=label(run, name, runs))
    for i, name in enumerate(names, start=1):
        target = desired(runs[0]["summary"], name, key)
        if isinstance(target, str):
            # d(t) or φ(t) is an expression: the desired value at each sample is where the true
            # slot (x_ref, y_ref) sits in the followed robot's frame.
            axes.plot(runs[0]["robots"][name]["t"], desired_series(runs[0], name, key),
                      color=f"C{i % 10}", ls=":", lw=1)
        elif target is not None:
            axes.axhline(target, color=f"C{i % 10}", ls=":", lw=1)
    axes.set_xlabel("t [s]")
    axes.set_ylabel(f"{text} [{unit}]")
    axes.grid(True, lw=0.3)
    legend(axes, fontsize=7)
    axes.set_title(title(runs, f"Formation {text} to the followed robot (desired dotted)"))
    save(figure, out_dir, filename, time_axes=axes)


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


def plot_commands(out_dir, runs, key, unit, filename, text):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    series = []
    for run in runs:
        for i, name in enumerate(run["robots"]):
            columns = run["robots"][name]
            series.append(columns[key])
            axes.plot(columns["t"], columns[key], color=f"C{i % 10}", lw=1, ls=run["style"]["ls"],
                      alpha=run["style"]["alpha"], label=label(run, name, runs))
    heading = f"{text} commands"
    limits = robust_limits(series)
    if limits:
        axes.set_ylim(limits[0], limits[1])
        heading += f" (axis clipped; full range {limits[2]:.3g} to {limits[3]:.3g} {unit})"
    axes.set_xlabel("t [s]")
    axes.set_ylabel(f"{text} [{unit}]")
    axes.grid(True, lw=0.3)
    legend(axes, fontsize=7)
    axes.set_title(title(runs, heading))
    save(figure, out_dir, filename, time_axes=axes)


def plot_errors(out_dir, runs):
    figure, axes = plt.subplots(figsize=(8, 4.5))
    for run in runs:
        for i, name in enumerate(run["robots"]):
            columns = run["robots"][name]
            error = [max(math.hypot(ex, ey), 1e-12) for ex, ey in zip(columns["e_x"], columns["e_y"])]
            axes.semilogy(columns["t"], error, color=f"C{i % 10}", lw=1, ls=run["style"]["ls"],
                          alpha=run["style"]["alpha"], label=label(run, name, runs))
    axes.axhline(0.05, color="k", ls=":", lw=1, label="0.05 m")
    axes.set_xlabel("t [s]")
    axes.set_ylabel("|e| [m]")
    axes.grid(True, which="both", lw=0.3)
    legend(axes, fontsize=7)
    axes.set_title(title(runs, "Tracking error |p - p_ref|"))
    save(figure, out_dir, "tracking_errors.png", time_axes=axes)


def plot_deviation(out_dir, runs):
    deviation = read_csv_by_robot(os.path.join(out_dir, "comparison.csv"))
    figure, axes = plt.subplots(figsize=(8, 4.5))
    reversing = {run["label"]: run["robots"] for run in runs}
    for i, name in enumerate(deviation):
        t, dpos = deviation[name]["t"], deviation[name]["dpos"]
        axes.plot(t, dpos, color=f"C{i % 10}", lw=1, label=name)
        # Thick where the robot drove backwards under the second backend, dotted-thick under the
        # first.
        for backend, ls in ((runs[0]["label"], "-"), (runs[1]["label"], ":")):
            v = reversing.get(backend, {}).get(name, {}).get("v", [])
            marked = [d if k < len(v) and v[k] < 0 else math.nan for k, d in enumerate(dpos)]
            if any(not math.isnan(m) for m in marked):
                axes.plot(t, marked, color=f"C{i % 10}", lw=4, ls=ls, alpha=0.35,
                          label=f"{name} driving backwards ({backend})")
    axes.set_xlabel("t [s]")
    axes.set_ylabel(f"|p_{runs[0]['label']} - p_{runs[1]['label']}| [m]")
    axes.grid(True, lw=0.3)
    legend(axes, fontsize=8)
    axes.set_title(title(runs, f"Position deviation, {runs[0]['label']} against {runs[1]['label']}"))
    save(figure, out_dir, "deviation.png", time_axes=axes)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    backends = comparison_backends(out_dir)
    comparison = bool(backends)
    if comparison:
        # The second backend solid, the reference dashed, further backends dash-dotted, dotted,
        # then alike (further backends come in name order: mujoco dash-dotted, then ode dotted).
        runs = [read_run(os.path.join(out_dir, backends[1]), backends[1], {"ls": "-", "alpha": 1.0}),
                read_run(os.path.join(out_dir, backends[0]), backends[0], {"ls": "--", "alpha": 0.6})]
        further_styles = ["-.", ":"]
        runs += [read_run(os.path.join(out_dir, b), b,
                          {"ls": further_styles[min(k, len(further_styles) - 1)], "alpha": 0.8})
                 for k, b in enumerate(backends[2:])]
    else:
        runs = [read_run(out_dir, "run", {"ls": "-", "alpha": 1.0})]
    if not runs[0]["robots"]:
        sys.exit(f"{out_dir}: trajectory.csv holds no samples")
    plot_trajectories(out_dir, runs)
    plot_formation(out_dir, runs, "distance", "m", "formation_distances.png", "distance")
    plot_formation(out_dir, runs, "angle", "rad", "formation_angles.png", "angle")
    plot_commands(out_dir, runs, "v_cmd", "m/s", "speed_commands.png", "Speed")
    plot_commands(out_dir, runs, "theta_cmd", "rad", "heading_commands.png", "Heading")
    plot_errors(out_dir, runs)
    if comparison and os.path.exists(os.path.join(out_dir, "comparison.csv")):
        plot_deviation(out_dir, runs)


if __name__ == "__main__":
    guarded(main)
