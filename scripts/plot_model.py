#!/usr/bin/python3
"""Figures of the plant model: friction against speed (paper Fig. 1a, 1b) and task torques.

Usage: plot_model.py FRICTION_CSV EXECUTIONS_CSV OUTPUT_DIR
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(row for row in f if not row.startswith("#")))


def friction_figures(rows, out):
    curves = defaultdict(lambda: ([], []))
    for r in rows:
        key = (float(r["wear"]), float(r["temperature"]), float(r["load"]))
        curves[key][0].append(float(r["speed"]))
        curves[key][1].append(float(r["friction"]))

    fig, ax = plt.subplots(figsize=(5, 3.5))
    cmap = plt.get_cmap("viridis")
    wears = sorted({k[0] for k in curves})
    for i, w in enumerate(wears):
        v, f = curves[(w, 30.0, 0.3)]
        ax.plot(v, f, color=cmap(i / max(1, len(wears) - 1)), label=f"w = {w:g}")
    ax.set_xlabel("motor speed (rad/s)")
    ax.set_ylabel("friction torque (N m)")
    ax.set_title("Wear effects (T = 30 °C, |τl| = 0.3)")
    ax.set_xlim(0, 250)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/friction_wear.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3.5))
    styles = {(33.0, 0.7): ("C0", "-"), (80.0, 0.7): ("C3", "-"),
              (33.0, 0.01): ("C0", "--"), (80.0, 0.01): ("C3", "--")}
    for (t, load), (color, ls) in styles.items():
        v, f = curves[(0.0, t, load)]
        ax.plot(v, f, color=color, linestyle=ls, label=f"T = {t:g} °C, |τl| = {load:g}")
    ax.set_xlabel("motor speed (rad/s)")
    ax.set_ylabel("friction torque (N m)")
    ax.set_title("Temperature and load effects (w = 0)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{out}/friction_temperature_load.png", dpi=120)
    plt.close(fig)


def torque_figure(rows, out):
    runs = defaultdict(lambda: ([], [], []))
    for r in rows:
        key = r["task"]
        runs[key][0].append(float(r["t"]))
        runs[key][1].append(float(r["tau1"]))
        runs[key][2].append(float(r["tau2"]))
    fig, axes = plt.subplots(len(runs), 1, figsize=(7, 2.2 * len(runs)), sharex=True)
    for ax, (task, (t, tau1, tau2)) in zip(axes, runs.items()):
        ax.plot(t, tau1, lw=0.7, label="joint 1 (axis 2)")
        ax.plot(t, tau2, lw=0.7, label="joint 2 (axis 3)")
        ax.set_ylabel("τ (N m)")
        ax.set_title(task, fontsize=9)
    axes[0].legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(f"{out}/task_torques.png", dpi=120)
    plt.close(fig)


def main():
    friction_csv, executions_csv, out = sys.argv[1:4]
    friction_figures(read(friction_csv), out)
    torque_figure(read(executions_csv), out)


if __name__ == "__main__":
    main()
