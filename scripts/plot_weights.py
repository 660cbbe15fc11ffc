#!/usr/bin/python3
"""The figure of a `repmon weights` folder, in the spirit of the paper's Fig. 5.

Usage: plot_weights.py OUTPUT_DIR   (reads weights.csv and fit.json, writes weights.png)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    return [float(r[name]) if r[name] not in ("", "nan") else math.nan for r in rows]


def main(folder):
    with open(os.path.join(folder, "weights.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "fit.json")) as f:
        fit = json.load(f)
    speed = column(rows, "bin_center")
    fig, (a, c) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(speed, column(rows, "mean_difference"), "o-", ms=3, label="m¹ − m⁰")
    a.plot(speed, column(rows, "total_variance"), "s-", ms=3, label="s¹ + s⁰")
    a.set_xlabel("speed (rad/s)"), a.legend(fontsize=8)
    a.set_title(f"Class statistics per bin ({fit['statistics']})", fontsize=9)
    c.plot(speed, column(rows, "scaled_weight"), "o", ms=3, label=f"{fit['criterion']} weights (scaled)")
    c.plot(speed, column(rows, "fitted_weight"), "-",
           label=f"fit: α={fit['alpha']:.3g}, β={fit['beta']:.3g}, A={fit['amplitude']:.3g}")
    c.set_xlabel("speed (rad/s)"), c.legend(fontsize=8)
    c.set_title("Weights and the sech·tanh fit (cf. Fig. 5b)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "weights.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
