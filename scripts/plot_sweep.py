#!/usr/bin/python3
"""Figure of a sweep folder written by `repmon run`: each key figure of cases.csv against the first
numeric swept parameter, one line per combination of the other swept values; failed cases are
left out (their count is in the title).

Usage: plot_sweep.py RESULTS_DIR   (reads cases.csv and summary.json, writes sweep.png)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_PANELS = 6


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(folder, "cases.csv")) as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys()) if rows else []
    # The columns after "case": one per swept parameter, then "seed" unless /seed is swept.
    swept = header[1 : 1 + len(summary["parameters"])]
    figures = header[header.index("status") + 1 : header.index("message")]
    ok = [r for r in rows if r["status"] == "ok"]
    if not ok or not figures:
        return
    numeric = [p for p in swept if all(number(r[p]) is not None for r in ok)]
    x_name = numeric[0] if numeric else "case"
    others = [p for p in swept if p != x_name]

    panels = figures[:MAX_PANELS]
    columns = 2 if len(panels) in (2, 4) else min(3, len(panels))
    lines = math.ceil(len(panels) / columns)
    fig, axes = plt.subplots(lines, columns, figsize=(4.2 * columns, 3.2 * lines), squeeze=False)
    groups = {}
    for r in ok:
        groups.setdefault(tuple(r[p] for p in others), []).append(r)
    for ax, name in zip(axes.flat, panels):
        for key, members in groups.items():
            members = sorted(members, key=lambda r: number(r[x_name]))
            xs = [number(r[x_name]) for r in members]
            ys = [number(r[name]) if r[name] not in ("", "nan") else math.nan for r in members]
            label = ", ".join(f"{p}={v}" for p, v in zip(others, key)) or None
            ax.plot(xs, ys, "o-", ms=3, lw=1, label=label)
        ax.set_xlabel(x_name)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(panels) :]:
        ax.axis("off")
    if len(groups) > 1 and len(groups) <= 8:
        axes.flat[0].legend(fontsize=7)
    fig.suptitle(
        f"{summary['study']} sweep: {summary['cases']} cases, {summary['failed']} failed", fontsize=10
    )
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "sweep.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_sweep.py RESULTS_DIR")
    main(sys.argv[1])
