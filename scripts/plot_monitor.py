#!/usr/bin/python3
"""The figure of one or more `repmon monitor` runs on the same log: each execution's distance to
the reference, the increments with the drift, and the CUSUM with the threshold and its alarms.

Usage: plot_monitor.py OUT.png TABLE.csv:SUMMARY.json[:LABEL] [TABLE.csv:SUMMARY.json[:LABEL] ...]
  TABLE.csv is what `repmon monitor` printed, SUMMARY.json what its --summary wrote.
  Without a task column the drift is drawn; with one, each task's (dotted).
"""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, name):
    return [float(r[name]) if r[name] != "" else math.nan for r in rows]


def drifts(summary):
    if summary.get("tasks"):
        return [(t["task"], t["drift"]["value"]) for t in summary["tasks"]]
    return [("", summary["drift"]["value"])]


def plot_run(axes, rows, summary, label, colour):
    x = list(range(len(rows)))
    distance, increment, cusum = (column(rows, n) for n in ("distance_to_reference", "increment",
                                                             "cusum"))
    axes[0].plot(x, distance, "o-", ms=2.5, color=colour, label=label)
    axes[1].plot(x, increment, "o-", ms=2.5, color=colour, label=label)
    for task, nu in drifts(summary):
        axes[1].axhline(nu, color=colour, ls=":" if task else "--", lw=1,
                        label=f"drift {task} {nu:.3g}".replace("  ", " "))
    axes[2].plot(x, cusum, "-", color=colour, label=label)
    h = summary.get("threshold")
    if h is not None:
        axes[2].axhline(h, color=colour, ls="--", lw=1, label=f"threshold {h:.3g}")
        alarms = [k for k, r in enumerate(rows) if r["alarm"] == "1"]
        axes[2].plot(alarms, [cusum[k] for k in alarms], "x", color=colour, ms=6)
    return [r["execution"] for r in rows]


def main(out, runs):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    labels = []
    for k, spec in enumerate(runs):
        parts = spec.split(":")
        table, summary_path = parts[0], parts[1]
        label = parts[2] if len(parts) > 2 else table
        with open(table) as f:
            rows = list(csv.DictReader(f))
        with open(summary_path) as f:
            summary = json.load(f)
        labels = plot_run(axes, rows, summary, label, colours[k % len(colours)])
    axes[0].set_ylabel("distance to reference")
    axes[1].set_ylabel("increment")
    axes[2].set_ylabel("CUSUM")
    axes[2].set_yscale("symlog", linthresh=1e-4)
    step = max(1, len(labels) // 12)
    axes[2].set_xticks(range(0, len(labels), step))
    axes[2].set_xticklabels(labels[::step], fontsize=8)
    axes[2].set_xlabel("execution (× alarm)")
    for a in axes:
        a.legend(fontsize=7, loc="upper left")
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
