#!/usr/bin/python3
"""Draws DIR/identify.png from DIR/identify.csv (`formation identify`): each step response of the
body against the first-order lag fitted to it (dashed) and the lag it was driven with (dotted).

    plot_identify.py DIR
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402


def main(directory):
    table = pd.read_csv(os.path.join(directory, "identify.csv"))
    with open(os.path.join(directory, "identify.json")) as f:
        fit = json.load(f)
    figure, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for axis, kind, unit in ((axes[0], "speed", "V [m/s]"), (axes[1], "heading", "θ [rad]")):
        steps = table[table.kind == kind]
        colours = plt.cm.viridis_r
        sizes = sorted(steps["size"].unique())
        for n, size in enumerate(sizes):
            step = steps[steps["size"] == size]
            colour = colours(0.15 + 0.75 * n / max(1, len(sizes) - 1))
            axis.plot(step.t, step.body, color=colour, lw=1.8,
                      label=f"{size:.3g}: fit {step.lambda_fit.iloc[0]:.3g}/s")
            axis.plot(step.t, step.fitted, color=colour, lw=1, ls="--")
            axis.plot(step.t, step.requested, color="0.4", lw=0.8, ls=":")
        # Long enough for the slowest fitted response to settle (six time constants).
        slowest = steps.lambda_fit.min()
        axis.set_xlim(0, min(steps.t.max(), max(0.3, 6.0 / slowest)))
        axis.set_xlabel("t [s] after the step")
        axis.set_ylabel(unit)
        request = fit["request_v"] if kind == "speed" else fit["request_theta"]
        axis.set_title(f"{kind} steps, driven with a lag of {request:.3g}/s")
        axis.grid(alpha=0.3)
        axis.legend(title="step: fitted lag (dashed)", fontsize=8)
    figure.suptitle(f"{fit['model_name']} under {fit['backend']}: body (solid), fitted "
                    f"first-order lag (dashed), the lag asked (dotted)")
    figure.tight_layout()
    path = os.path.join(directory, "identify.png")
    temporary = path[:-4] + ".tmp.png"
    figure.savefig(temporary, dpi=110)
    os.replace(temporary, path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
