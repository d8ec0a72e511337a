#!/usr/bin/python3
"""The RMS error per depth of a string of followers (sweeps/strings.yaml, scenes/string_8.yaml):
one line per law and backend, from the sweep directory's results.csv.

Usage: plot_strings.py SWEEP_DIR [OUT.png]   (default: SWEEP_DIR/strings_rms_per_depth.png)

Robot rN of the string is at depth N (r0 is the leader). Prints the table it draws."""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas


def main(sweep_dir, out):
    results = pandas.read_csv(f"{sweep_dir}/results.csv", float_precision="round_trip")
    results = results[results["backend"].isin(["ideal", "bullet", "ode"])]
    robots = sorted((c[:-len(".rms_error_last25")] for c in results.columns
                     if c.endswith(".rms_error_last25")), key=lambda name: int(name[1:]))
    if not robots or any(not name[1:].isdigit() for name in robots):
        sys.exit(f"{sweep_dir}: not a sweep of scenes/string_8.yaml (robots r0, r1, ...)")
    figure, axes = plt.subplots(figsize=(7.5, 4.5))
    styles = {"ideal": "-", "bullet": "--", "ode": ":"}
    colours = {}
    print("law, backend: RMS error over the last quarter [m] at depth " +
          ", ".join(str(d) for d in range(len(robots))))
    for _, row in results.iterrows():
        rms = [row[f"{name}.rms_error_last25"] for name in robots]
        law = row["follower_law"]
        colour = colours.setdefault(law, f"C{len(colours)}")
        axes.semilogy(range(len(robots)), rms, styles[row["backend"]], marker="o", color=colour,
                      label=f"{law}, {row['backend']}")
        print(f"{law}, {row['backend']}: " + ", ".join(f"{value:.3g}" for value in rms))
    axes.axhline(0.05, color="grey", linewidth=0.8)
    axes.text(0, 0.055, "5 cm", color="grey", fontsize=8)
    axes.set_xlabel("depth (hops from the leader)")
    axes.set_ylabel("RMS error, last quarter [m]")
    axes.set_title("A string of 8 followers of followers: the error per depth")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8, ncol=2)
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else
         f"{sys.argv[1]}/strings_rms_per_depth.png")
