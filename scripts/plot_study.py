#!/usr/bin/python3
"""Figures of one study folder written by `repmon run`, in the spirit of the paper's Figs. 2-6.

Usage: plot_study.py RESULTS_DIR   (reads summary.json and the study's CSV tables, writes PNGs)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def table(folder, name):
    with open(os.path.join(folder, name)) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows] for k in rows[0]}


def save(fig, folder, name):
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=110)
    plt.close(fig)


def wear_test(folder, summary):
    t = table(folder, "torques.csv")
    d = table(folder, "densities.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.3))
    x_key = next(iter(d))  # torque, or weighted_torque
    for key, label in (("first", "τ⁰"), ("second", "τ¹"), ("last", "τ last")):
        a.plot(t["t"], t[key], lw=0.6, label=label)
        b.plot(d[x_key], d[key], label=label)
    a.set_xlabel("t (s)"), a.set_ylabel("τ (N m)"), a.legend(fontsize=8)
    b.set_xlabel("weighted τ" if x_key == "weighted_torque" else "τ (N m)"), b.set_ylabel("density")
    b.legend(fontsize=8)
    a.set_title("Torque (cf. Fig. 2a)", fontsize=9), b.set_title("Density estimates (cf. Fig. 2b)", fontsize=9)
    save(fig, folder, "fig2_torque_and_densities.png")

    f = table(folder, "friction_curves.csv")
    ind = table(folder, "indicators.csv")
    fig, axes = plt.subplots(2, 2, figsize=(9, 6))
    n = int(max(f["execution"])) + 1
    cmap = plt.get_cmap("viridis")
    for j in range(n):
        xs = [v for e, v in zip(f["execution"], f["speed"]) if int(e) == j]
        ys = [y for e, y in zip(f["execution"], f["friction"]) if int(e) == j]
        axes[0][0].plot(xs, ys, color=cmap(j / max(1, n - 1)), lw=0.8)
    axes[0][0].set_xlabel("motor speed (rad/s)"), axes[0][0].set_ylabel("τf (N m)")
    axes[0][0].set_title("Friction per execution (cf. Fig. 3a)", fontsize=9)
    axes[0][1].plot(ind["execution"], ind["distance_to_reference"], "o-", ms=3)
    axes[0][1].set_title("H(p⁰, pʲ) (cf. Fig. 3b)", fontsize=9)
    axes[1][0].plot(ind["execution"], ind["increment"], "o-", ms=3, label="H(pʲ⁻¹, pʲ)")
    axes[1][0].axhline(summary["drift"]["value"], color="k", ls="--", lw=0.8, label="ν")
    axes[1][0].legend(fontsize=8), axes[1][0].set_title("Increments (cf. Fig. 3c)", fontsize=9)
    axes[1][1].plot(ind["execution"], ind["cusum"], "o-", ms=3)
    axes[1][1].set_title("CUSUM (cf. Fig. 3d)", fontsize=9)
    for ax in (axes[0][1], axes[1][0], axes[1][1]):
        ax.set_xlabel("execution j")
    save(fig, folder, "fig3_wear_monitoring.png")


def mixed_tasks(folder, summary):
    e = table(folder, "envelope.csv")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.fill_between(e["execution"], e["envelope_min"], e["envelope_max"], color="0.7",
                    label=f"CUSUM envelope ({summary['mixes']} mixes)")
    top = max(e["envelope_max"]) or 1.0
    wmax = max(e["wear"]) or 1.0
    ax.plot(e["execution"], [w / wmax * top for w in e["wear"]], "k--", lw=1, label="wear (scaled)")
    ax.set_xlabel("execution j"), ax.set_ylabel("CUSUM")
    ax.set_title("Mixed tasks (cf. Fig. 4)", fontsize=9)
    ax.legend(fontsize=8)
    save(fig, folder, "fig4_mixed_tasks.png")


def weights(folder, summary):
    s = table(folder, "class_statistics.csv")
    b = table(folder, "weights_by_speed.csv")
    fig, (a, c) = plt.subplots(1, 2, figsize=(9, 3.5))
    a.plot(s["speed"], s["mean_difference"], ".", ms=1, alpha=0.4, label="m¹ − m⁰")
    a.plot(s["speed"], s["total_variance"], ".", ms=1, alpha=0.4, label="s¹ + s⁰")
    a.plot(b["speed"], b["worst_mean_difference"], "k-", lw=1)
    a.plot(b["speed"], b["worst_total_variance"], "k-", lw=1, label="worst case")
    a.set_xlabel("motor speed (rad/s)"), a.legend(fontsize=8, markerscale=8)
    a.set_title("Average effects (cf. Fig. 5a)", fontsize=9)
    c.plot(b["speed"], b["scaled_weight"], "o", ms=3, label="worst-case weights (scaled)")
    c.plot(b["speed"], b["fitted_weight"], "-", label=f"fit: α={summary['alpha']:.3g}, β={summary['beta']:.3g}")
    c.set_xlabel("motor speed (rad/s)"), c.legend(fontsize=8)
    c.set_title("Optimal weights (cf. Fig. 5b)", fontsize=9)
    save(fig, folder, "fig5_weights.png")


def detection(folder, summary):
    p = table(folder, "pd.csv")
    x = p["delta_t"] if summary["study"] == "pd-temperature" else p["fault_wear"]
    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    for key, label in (("pd_raw", "raw data"), ("pd_weighted", "weighted data")):
        lo = [max(0.0, v - l) for v, l in zip(p[key], p[key + "_lower"])]
        hi = [max(0.0, u - v) for v, u in zip(p[key], p[key + "_upper"])]
        ax.errorbar(x, p[key], yerr=[lo, hi], marker="o", ms=3, capsize=2, label=label)
    ax.axhline(0.9, color="k", ls=":", lw=0.8)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("ΔT (°C)" if summary["study"] == "pd-temperature" else "wc")
    ax.set_ylabel(f"Pd at Pf = {summary['pf']}")
    ax.set_title("Detection (cf. Fig. 6a)" if summary["study"] == "pd-temperature" else "Detection (cf. Fig. 6b)", fontsize=9)
    ax.legend(fontsize=8)
    save(fig, folder, "fig6_detection.png")


SIGNAL_LABELS = {"raw": "τ (1-D, raw)", "weighted": "τ (1-D, weighted)",
                 "torque_speed": "(τ, φ̇) (2-D)", "two_joints": "(τ₁, τ₂) (2-D)"}


def multivariate(folder, summary):
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for ax, name, axis, label in ((axes[0], "pd_temperature.csv", "delta_t", "ΔT (°C)"),
                                  (axes[1], "pd_wear.csv", "fault_wear", "wc")):
        p = table(folder, name)
        for signal in summary["signals"]:
            key = "pd_" + signal
            lo = [max(0.0, v - l) for v, l in zip(p[key], p[key + "_lower"])]
            hi = [max(0.0, u - v) for v, u in zip(p[key], p[key + "_upper"])]
            ax.errorbar(p[axis], p[key], yerr=[lo, hi], marker="o", ms=3, capsize=2,
                        label=SIGNAL_LABELS[signal])
        ax.axhline(0.9, color="k", ls=":", lw=0.8)
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(label), ax.set_ylabel(f"Pd at Pf = {summary['pf']}")
        ax.legend(fontsize=7)
    axes[0].set_title("Against the temperature spread", fontsize=9)
    axes[1].set_title("Against the fault size", fontsize=9)
    iso = table(folder, "isolation.csv")
    for joint, marker in ((1, "o"), (2, "s")):
        zs = [(a, b) for w, a, b in zip(iso["worn_joint"], iso["z_joint1"], iso["z_joint2"]) if int(w) == joint]
        axes[2].plot([a for a, _ in zs], [b for _, b in zs], marker, ms=4, alpha=0.6, ls="none",
                     label=f"joint {joint} worn")
    lim = [min(min(iso["z_joint1"]), min(iso["z_joint2"])), max(max(iso["z_joint1"]), max(iso["z_joint2"]))]
    axes[2].plot(lim, lim, "k--", lw=0.8, label="marginal rule's boundary")
    axes[2].set_xlabel("z, joint 1 marginal"), axes[2].set_ylabel("z, joint 2 marginal")
    axes[2].set_title("Isolation from the (τ₁, τ₂) density", fontsize=9)
    axes[2].legend(fontsize=7)
    save(fig, folder, "multivariate.png")


def benchmark(folder, summary):
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharey=True)
    styles = {"raw": "-", "weighted": "--"}
    for col, (name, axis, label) in enumerate((("pd_temperature.csv", "delta_t", "ΔT (°C)"),
                                               ("pd_wear.csv", "fault_wear", "wc"))):
        with open(os.path.join(folder, name)) as f:
            rows = list(csv.DictReader(f))
        detectors = list(dict.fromkeys(r["detector"] for r in rows))
        drawn = [0, 0]  # curves per panel row, for distinct colours (tab20 has 20)
        for detector in detectors:
            mine = [r for r in rows if r["detector"] == detector]
            row = 0 if mine[0]["family"] == "density" else 1
            data = "weighted" if detector.endswith("weighted") else "raw"
            axes[row][col].plot([float(r[axis]) for r in mine], [float(r["pd"]) for r in mine],
                                styles[data], marker="o", ms=2, lw=1, label=detector,
                                color=plt.get_cmap("tab20")(drawn[row] % 20))
            drawn[row] += 1
        for row in (0, 1):
            axes[row][col].axhline(0.9, color="k", ls=":", lw=0.8)
            axes[row][col].set_xlabel(label)
            axes[row][col].set_ylim(-0.02, 1.02)
    axes[0][0].set_ylabel(f"Pd at Pf = {summary['pf']}"), axes[1][0].set_ylabel(f"Pd at Pf = {summary['pf']}")
    axes[0][0].set_title("Distances between density estimates", fontsize=9)
    axes[0][1].set_title("Distances between density estimates", fontsize=9)
    axes[1][0].set_title("Sample distances and features", fontsize=9)
    axes[1][1].set_title("Sample distances and features", fontsize=9)
    for row in (0, 1):
        axes[row][1].legend(fontsize=6, ncol=2, loc="center left", bbox_to_anchor=(1.0, 0.5))
    save(fig, folder, "benchmark.png")


def alarms(folder, summary):
    targets = summary["plan"]["arl_targets"]
    sizes = summary["plan"]["fault_sizes"]
    horizon = summary["plan"]["horizon"]
    monitors = list(summary["monitors"])
    fig, axes = plt.subplots(2, len(targets) + 1, figsize=(4.2 * (len(targets) + 1), 7), squeeze=False)
    colours = {name: plt.get_cmap("tab10")(k % 10) for k, name in enumerate(monitors)}
    for row, shape in enumerate(("step", "profile")):
        for col, target in enumerate(targets):
            ax = axes[row][col]
            for k, name in enumerate(monitors):
                delays = summary["monitors"][name]["arl"][col]["calibrated"]["delays_" + shape]
                style = "-" if name.endswith("consecutive") else "--"
                x = [w + 0.4 * (k - len(monitors) / 2) for w in sizes]  # spread the markers apart
                med = [horizon if d["median"] is None else d["median"] for d in delays]
                lo = [m - (d["q25"] if d["q25"] is not None else horizon) for m, d in zip(med, delays)]
                hi = [(d["q75"] if d["q75"] is not None else horizon) - m for m, d in zip(med, delays)]
                ax.errorbar(x, med, yerr=[lo, hi], fmt=style, marker="o", ms=3, lw=1, capsize=2,
                            color=colours[name], label=name)
                censored = [(xi, horizon) for xi, d in zip(x, delays) if d["median"] is None]
                if censored:
                    ax.plot(*zip(*censored), "x", color=colours[name], ms=7)
            ax.axhline(horizon, color="k", ls=":", lw=0.8)
            ax.set_yscale("symlog", linthresh=1)
            ax.set_ylim(-0.3, 1.5 * horizon)
            ax.set_xlabel("fault size wc")
            ax.set_ylabel("delay (executions)")
            ax.set_title(f"{shape}, calibrated to ARL₀ = {target:g} (median, quartiles; × beyond horizon)",
                         fontsize=8)
        ax = axes[row][len(targets)]
        if row == 1:
            ax.axis("off")
            axes[0][len(targets) - 1].legend(fontsize=6, loc="upper right")
            continue
        for col, target in enumerate(targets):
            for k, name in enumerate(monitors):
                e = summary["monitors"][name]["arl"][col]["designed"]["in_control"]
                y = k + 0.35 * (col - (len(targets) - 1) / 2)
                rl = e["run_length"] if e["run_length"] is not None else e["steps"]
                lo = e["run_length_lower"]
                hi = e["run_length_upper"] if e["run_length_upper"] is not None else 10 * max(targets)
                ax.plot([lo, hi], [y, y], color=f"C{col}", lw=1)
                ax.plot(rl, y, "o" if e["run_length"] is not None else ">", color=f"C{col}", ms=4,
                        label=f"ARL₀ = {target:g}" if k == 0 else None)
            ax.axvline(target, color=f"C{col}", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.set_yticks(range(len(monitors)))
        ax.set_yticklabels(monitors, fontsize=6)
        ax.set_xlabel("measured in-control run length (executions)")
        ax.set_title("In-control run length, designed thresholds (95 %)", fontsize=8)
        ax.legend(fontsize=6)
    save(fig, folder, "alarms.png")


def in_control(folder, summary):
    """Per window length and target: each commissioning's measured conditional ARL by design."""
    with open(os.path.join(folder, "windows.csv")) as f:
        rows = list(csv.DictReader(f))
    targets = summary["plan"]["arl_targets"]
    monitors = list(summary["monitors"])
    lengths = sorted({int(r["commissioning"]) for r in rows})
    designs = ["gamma", "resampled", "exchangeable", "guaranteed"]
    fig, axes = plt.subplots(len(lengths), len(targets), figsize=(5.2 * len(targets), 4.2 * len(lengths)),
                             squeeze=False)
    for row, length in enumerate(lengths):
        for col, target in enumerate(targets):
            ax = axes[row][col]
            ceiling = 30 * target
            for k, name in enumerate(monitors):
                for d, design in enumerate(designs):
                    charts = [(int(r["steps"]) / int(r["false_alarms"]) if int(r["false_alarms"]) else ceiling,
                               r["promise_withheld"] == "1")
                              for r in rows if r["monitor"] == name and int(r["commissioning"]) == length
                              and r["design"] == design and float(r["arl_target"]) == target
                              and r["threshold"] != "nan"]
                    if not charts:
                        continue
                    y = k + 0.2 * (d - 1.5)
                    for withheld in (False, True):
                        x = [min(c, ceiling) for c, w in charts if w == withheld]
                        ax.plot(x, [y] * len(x), "|", color="0.6" if withheld else f"C{d}", ms=5, alpha=0.6,
                                label=design if k == 0 and not withheld else None)
                    carl = sorted(c for c, _ in charts)
                    ax.plot(carl[len(carl) // 2], y, "o", color=f"C{d}", ms=4)
            ax.axvline(target, color="k", ls=":", lw=0.8)
            ax.set_xscale("log")
            ax.set_xlim(1, 1.2 * ceiling)
            ax.set_yticks(range(len(monitors)))
            ax.set_yticklabels(monitors, fontsize=6)
            ax.set_xlabel("CARL on the held-out sequences (executions)")
            ax.set_title(f"n = {length}, ARL₀ = {target:g} (| each, grey: promise withheld, o median)",
                         fontsize=8)
            ax.legend(fontsize=6, loc="lower right")
    save(fig, folder, "in_control.png")


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    {"wear-test": wear_test, "mixed-tasks": mixed_tasks, "weights": weights,
     "pd-temperature": detection, "pd-wear": detection,
     "multivariate": multivariate, "benchmark": benchmark, "alarms": alarms,
     "in-control": in_control}[summary["study"]](folder, summary)


if __name__ == "__main__":
    main()
