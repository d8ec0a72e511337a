#!/usr/bin/env python3
"""Figures of a sweep directory (formation plot DIR): each metric of points.csv against each
grid key (median and the 5-95 % band over the samples, one line per value of the other grid
keys, ideal dashed and physics solid), and for a two-key grid a heat map of the success
fraction per backend (a three-key grid: one row of heat maps per value of its first key, e.g.
per law). Writes DIR/sweep_<metric>_vs_<key>.png and DIR/sweep_success.png."""

import math
import os
import sys

import matplotlib

from run_files import BadRunFile, guarded, read_csv

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = [
    ("success_fraction", "success fraction (ok, every robot within 0.05 m)"),
    ("max_final_error", "max final |e| [m]"),
    ("max_settling_time", "max settling time [s]"),
    ("max_backwards_fraction", "max fraction of time reversing"),
    ("differences", "differences physics vs ideal"),
    ("mode_differences", "formation-mode differences (reversing, sides, settling)"),
]
STYLES = ["--", "-", "-.", (0, (5, 1, 1, 1))]  # the sweep's backends in their order


def style(backend, backends):
    """The line style of a backend's rows (a comparison's dotted), by its place among the
    sweep's `backends` (results.csv's order): the reference dashed, the next solid, ..."""
    if backend.startswith("compare"):
        return ":"
    runs = [b for b in backends if not b.startswith("compare")]
    return STYLES[runs.index(backend) % len(STYLES)]


def is_compare(backend):
    return backend.startswith("compare")


def row_backends(rows):
    """The backends of the rows in the order they first appear (results.csv's order)."""
    seen = []
    for row in rows:
        if row["backend"] not in seen:
            seen.append(row["backend"])
    return seen


def number(text):
    try:
        value = float(text)
    except ValueError:
        return None
    return value


def read_points(directory):
    path = os.path.join(directory, "points.csv")
    if not os.path.exists(path):
        sys.exit(f"formation plot: {path} is missing; run `formation collect {directory}` once "
                 "the cases are done")
    rows = read_csv(path)
    header = list(rows[0].keys()) if rows else []
    if rows and "samples" not in header:
        raise BadRunFile(f"{path}:1: no samples column; the file is not a sweep's points.csv")
    keys = header[2:header.index("samples")] if rows else []
    return rows, keys


def axis_values(rows, key):
    values = []
    for row in rows:
        if row[key] not in values:
            values.append(row[key])
    numeric = all(number(v) is not None for v in values)
    return values, numeric


def column(row, metric, statistic):
    name = metric if metric == "success_fraction" else f"{metric}.{statistic}"
    value = number(row.get(name, "") or "nan")
    return math.nan if value is None else value


def plot_metric(directory, rows, keys, metric, label, key):
    values, numeric = axis_values(rows, key)
    others = [k for k in keys if k != key]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    drawn = False
    groups = {}
    for row in rows:
        groups.setdefault((row["backend"],) + tuple(row[k] for k in others), []).append(row)
    # One colour per backend (and comparison row), in results.csv's order; the values of the
    # other keys are the line style, or without other keys the backend's own style.
    colours = {b: f"C{k % 10}" for k, b in enumerate(row_backends(rows))}
    dashes = {}
    for (backend, *other_values), group in sorted(groups.items()):
        colour = colours[backend]
        line_style = (style(backend, row_backends(rows)) if not others else
                      dashes.setdefault(tuple(other_values),
                                        ["-", "--", ":", "-.", (0, (5, 1, 1, 1))][len(dashes) % 5]))
        compare_metric = metric in ("differences", "mode_differences")
        if compare_metric and not is_compare(backend):
            continue
        if not compare_metric and is_compare(backend) and metric != "success_fraction":
            continue
        xs = [values.index(r[key]) if not numeric else float(r[key]) for r in group]
        medians = [column(r, metric, "q50") for r in group]
        if all(math.isnan(m) for m in medians):
            continue
        name = backend + "".join(f", {k}={v}" for k, v in zip(others, other_values))
        line, = ax.plot(xs, medians, linestyle=line_style, color=colour, marker="o", ms=3,
                        label=name)
        if metric != "success_fraction":
            low = [column(r, metric, "q05") for r in group]
            high = [column(r, metric, "q95") for r in group]
            ax.fill_between(xs, low, high, color=line.get_color(), alpha=0.12)
        drawn = True
    if not drawn:
        plt.close(fig)
        return None
    if not numeric:
        ax.set_xticks(range(len(values)), values)
    ax.set_xlabel(key)
    ax.set_ylabel(label)
    ax.set_title(f"{label} against {key}\n(median over the samples, 5-95 % band)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = os.path.join(directory, f"sweep_{metric}_vs_{key.replace('[', '_').replace(']', '').replace('*', 'all')}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_heat_map(directory, rows, keys):
    """The success fraction over a two-key grid, one panel per backend; over a three-key grid
    (a law, say, then two keys) one row of those panels per value of the first key."""
    if len(keys) not in (2, 3):
        return None
    facet_key = keys[0] if len(keys) == 3 else None
    y_key, x_key = keys[-2], keys[-1]
    facets = axis_values(rows, facet_key)[0] if facet_key else [None]
    backends = row_backends(rows)
    xs, _ = axis_values(rows, x_key)
    ys, _ = axis_values(rows, y_key)
    fig, axes = plt.subplots(len(facets), len(backends),
                             figsize=(4.2 * len(backends) + 1.5, 3.6 * len(facets) + 0.4),
                             squeeze=False, constrained_layout=True)
    image = None
    for facet, panel_row in zip(facets, axes):
        for ax, backend in zip(panel_row, backends):
            grid = [[math.nan] * len(xs) for _ in ys]
            for row in rows:
                if row["backend"] == backend and (facet is None or row[facet_key] == facet):
                    grid[ys.index(row[y_key])][xs.index(row[x_key])] = column(
                        row, "success_fraction", "")
            image = ax.imshow(grid, origin="lower", cmap="viridis", vmin=0, vmax=1, aspect="auto")
            for i, line in enumerate(grid):
                for j, value in enumerate(line):
                    if not math.isnan(value):
                        ax.text(j, i, f"{value:.2g}", ha="center", va="center",
                                color="white" if value < 0.6 else "black", fontsize=8)
            ax.set_xticks(range(len(xs)), xs)
            ax.set_yticks(range(len(ys)), ys)
            ax.set_xlabel(x_key)
            ax.set_ylabel(y_key)
            title = ("same formation mode on both" if backend == "compare"
                     else f"{backend[len('compare_'):]}: same formation mode as the first"
                     if is_compare(backend) else f"{backend}: success")
            ax.set_title(title if facet is None else f"{facet_key} = {facet}\n{title}",
                         fontsize=10)
            if ax is not panel_row[0]:
                ax.set_ylabel("")
                ax.set_yticklabels([])
    fig.colorbar(image, ax=axes.ravel().tolist(), shrink=0.85, label="fraction of cases")
    path = os.path.join(directory, "sweep_success.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_sweep.py SWEEP_DIR")
    directory = sys.argv[1]
    rows, keys = read_points(directory)
    written = []
    for key in keys:
        for metric, label in METRICS:
            path = plot_metric(directory, rows, keys, metric, label, key)
            if path:
                written.append(path)
    heat = plot_heat_map(directory, rows, keys)
    if heat:
        written.append(heat)
    for path in written:
        print(f"wrote {path}")


if __name__ == "__main__":
    guarded(main)
