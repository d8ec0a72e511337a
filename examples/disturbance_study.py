#!/usr/bin/python3
"""The disturbance-robustness study from Python: run sweeps/disturbance_robustness.yaml (gain k
against disturbance amplitude, ideal model and Bullet physics), then draw, per backend, where
every robot ends within 5 cm of its slot.

    PYTHONPATH=build/python examples/disturbance_study.py [--out runs/disturbance_py] [--png FILE]

Needs the package built (tools/setup.sh) and matplotlib. The results are those of
`formation sweep sweeps/disturbance_robustness.yaml`; success is the sweep's own criterion.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import formation

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SUCCESS = 0.05  # [m]: every robot within this of its slot at the end


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=os.path.join(ROOT, "runs", "disturbance_py"),
                        help="sweep directory (resumed if it exists)")
    parser.add_argument("--png", default=None, help="figure (default: OUT/success.png)")
    parser.add_argument("--jobs", type=int, default=0, help="cases at once (0: one per core)")
    parser.add_argument("--duration", type=float, default=None,
                        help="simulated seconds per case (default: the sweep's 30 s)")
    args = parser.parse_args()

    settings = {"time.duration": args.duration} if args.duration else None
    results = formation.sweep(os.path.join(ROOT, "sweeps", "disturbance_robustness.yaml"),
                              out=args.out, jobs=args.jobs, settings=settings)
    runs = results[results["backend"] != "compare"].copy()
    runs["success"] = (runs["status"] == "ok") & (runs["max_final_error"] < SUCCESS)
    table = runs.pivot_table(index="controller.k", columns=["backend", "amp"], values="success")

    figure, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, backend in zip(axes, ["ideal", "bullet"]):
        grid = table[backend]
        ax.imshow(grid.to_numpy(dtype=float), origin="lower", cmap="RdYlGn", vmin=0, vmax=1,
                  aspect="auto")
        ax.set_xticks(range(len(grid.columns)), [f"{a:g}" for a in grid.columns])
        ax.set_yticks(range(len(grid.index)), [f"{k:g}" for k in grid.index])
        ax.set_xlabel("disturbance amplitude (v and θ)")
        ax.set_title(f"{backend}: all robots within {SUCCESS * 100:g} cm at the end")
        for (i, k), (j, amp) in ((p, q) for p in enumerate(grid.index)
                                 for q in enumerate(grid.columns)):
            ax.text(j, i, "yes" if grid.loc[k, amp] else "no", ha="center", va="center")
    axes[0].set_ylabel("switching gain k")
    figure.tight_layout()
    png = args.png or os.path.join(args.out, "success.png")
    figure.savefig(png, dpi=110)
    print(f"{len(runs)} runs; figure in {png}")
    for backend in ("ideal", "bullet"):
        print(f"{backend}:")
        print(table[backend].astype(int).to_string())


if __name__ == "__main__":
    main()
