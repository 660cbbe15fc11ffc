#!/usr/bin/python3
"""Writes the comparison of the alarms study's threshold designs on the same sequences: the
in-control run length each design's thresholds give against their target, and the detection
delays they buy, beside the delays at thresholds calibrated in hindsight to the target.

Each folder is one run of the alarms study that differs from the others only in `arl_method` and
`arl_guarantee` (checked). The calibrated delays are the first folder's: calibration scales a
design's thresholds per joint until the in-control sequences give one false alarm per target's
worth of executions, so it is the same budget whichever design it starts from.

Usage: alarms_designs_report.py REPORT.md NAME=STUDY_DIR [NAME=STUDY_DIR ...]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import alarms_report  # noqa: E402

DESIGN_KEYS = ("arl_method", "arl_guarantee", "arl_tolerance", "bootstrap_replicates")


def load_runs(pairs):
    runs = []
    for pair in pairs:
        name, folder = pair.split("=", 1)
        runs.append((name, folder, alarms_report.load(folder, "summary.json"),
                     alarms_report.load(folder, "config.resolved.json")))
    same = [{k: v for k, v in config.items() if k not in DESIGN_KEYS} for _, _, _, config in runs]
    if any(s != same[0] for s in same[1:]):
        sys.exit("alarms_designs_report.py: the runs differ in more than their threshold design")
    return runs


def run_length_cell(entry, target):
    mark = "" if alarms_report.holds(entry, target) else " ✗"
    return alarms_report.run_length(entry) + mark


def ratio(entry, target):
    rl = entry["run_length"]
    return "—" if rl is None else f"{rl / target:.2f}"


def in_control_table(runs, monitors):
    targets = runs[0][2]["plan"]["arl_targets"]
    commissionings = 2 * runs[0][2]["plan"]["sequences"]  # both joints of every sequence
    head = "| monitor | design | " + " | ".join(
        f"run length at ARL₀ = {a:g} [95 %] | ÷ target | promise withheld" for a in targets)
    lines = [head + " |", "|---|---" + "|---|---|---" * len(targets) + "|"]
    for monitor in monitors:
        for name, _, summary, _ in runs:
            cells = []
            for a, target in enumerate(targets):
                at = summary["monitors"][monitor]["arl"][a]
                entry = at["designed"]["in_control"]
                cells += [run_length_cell(entry, target), ratio(entry, target),
                          f"{at['promise_withheld']}/{commissionings}"]
            lines.append(f"| {monitor} | {name} | " + " | ".join(cells) + " |")
    return lines


def delay_table(runs, monitors, a):
    sizes = runs[0][2]["plan"]["fault_sizes"]
    head = ("| monitor | thresholds | " + " | ".join(f"step wc {w:g}" for w in sizes) + " | "
            + " | ".join(f"profile wc {w:g}" for w in sizes) + " |")
    lines = [head, "|---|---" + "|---" * (2 * len(sizes)) + "|"]
    rows = [(name, summary, "designed") for name, _, summary, _ in runs]
    rows.append(("calibrated", runs[0][2], "calibrated"))
    for monitor in monitors:
        for name, summary, kind in rows:
            entry = summary["monitors"][monitor]["arl"][a][kind]
            cells = [alarms_report.delay_cell(d) for shape in ("step", "profile") for d in entry["delays_" + shape]]
            lines.append(f"| {monitor} | {name} | " + " | ".join(cells) + " |")
    return lines


def plot(runs, monitors, path):
    """Run length ÷ target per monitor and design, with the Poisson interval, one panel per target."""
    targets = runs[0][2]["plan"]["arl_targets"]
    fig, axes = plt.subplots(1, len(targets), figsize=(5.5 * len(targets), 4.2), sharey=True, squeeze=False)
    for a, (ax, target) in enumerate(zip(axes[0], targets)):
        for d, (name, _, summary, _) in enumerate(runs):
            xs, ys, low, high = [], [], [], []
            for m, monitor in enumerate(monitors):
                entry = summary["monitors"][monitor]["arl"][a]["designed"]["in_control"]
                if entry["run_length"] is None:
                    continue
                y = entry["run_length"] / target
                upper = entry["run_length_upper"]
                xs.append(m + (d - (len(runs) - 1) / 2) * 0.2)
                ys.append(y)
                low.append(y - entry["run_length_lower"] / target)
                high.append((upper / target - y) if upper is not None else 0.0)
            ax.errorbar(xs, ys, yerr=[low, high], fmt="o", capsize=3, label=name)
        ax.axhline(1.0, color="grey", lw=1)
        ax.set_yscale("log")
        ax.set_xticks(range(len(monitors)))
        ax.set_xticklabels([m.replace("_consecutive", "") for m in monitors], rotation=20, fontsize=8)
        ax.set_title(f"ARL₀ = {target:g}")
    axes[0][0].set_ylabel("measured run length ÷ target (95 % interval)")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def verdicts(runs, monitors):
    """Per target and design: how many monitors keep the promise, the spread of run length ÷ target,
    and the fault runs detected within the horizon (the cost of a longer threshold), beside the
    calibrated thresholds'."""
    lines = []
    for a, target in enumerate(runs[0][2]["plan"]["arl_targets"]):
        lines.append(f"- ARL₀ = {target:g}:")
        rows = [(name, summary, "designed") for name, _, summary, _ in runs]
        rows.append(("calibrated", runs[0][2], "calibrated"))
        for name, summary, kind in rows:
            detected = total = 0
            for monitor in monitors:
                entry = summary["monitors"][monitor]["arl"][a][kind]
                for shape in ("step", "profile"):
                    detected += sum(d["detected"] for d in entry["delays_" + shape])
                    total += sum(d["runs"] for d in entry["delays_" + shape])
            text = f"  - {name}: {detected} of {total} fault runs detected within the horizon"
            if kind == "designed":
                entries = [summary["monitors"][m]["arl"][a]["designed"]["in_control"] for m in monitors]
                kept = sum(alarms_report.holds(e, target) for e in entries)
                ratios = [e["run_length"] / target for e in entries if e["run_length"] is not None]
                silent = len(entries) - len(ratios)
                spread = f"run length ÷ target {min(ratios):.2f}–{max(ratios):.2f}" if ratios else ""
                if silent:
                    spread += (", " if spread else "") + f"{silent} without a false alarm"
                text = (f"  - {name}: the run length's interval reaches the target for {kept} of {len(monitors)} "
                        f"monitors, {spread}; {detected} of {total} fault runs detected within the horizon")
            lines.append(text + ".")
    return lines


def main():
    out, runs = sys.argv[1], load_runs(sys.argv[2:])
    summary, config = runs[0][2], runs[0][3]
    first, count = alarms_report.commissioning_window(summary, config)
    names = ", ".join(f"**{name}** (`{os.path.basename(folder.rstrip('/'))}`: {alarms_report.design_text(c)})"
                      for name, folder, _, c in runs)
    consecutive = [m for m in summary["monitors"] if m.endswith("_consecutive")]
    reference = [m for m in summary["monitors"] if m.endswith("_reference")]
    lines = ["# Alarms: what each threshold design promises and what it costs", "",
             "Generated by `scripts/alarms_designs_report.py` (`scripts/reproduce.sh`). The alarms study's "
             f"{summary['plan']['sequences']} fault-free sequences, every monitor commissioned on {count} executions "
             f"from execution {first} on (the warm-up ends at {summary['plan']['warmup_end']}), its thresholds "
             "designed: " + names + ". The fault runs start from execution "
             f"{config['earliest_onset']} on, the same runs for every design.", "",
             "## In-control run length of the consecutive monitors", "",
             "Monitored executions per false alarm after the commissioning at the designed thresholds, both joints "
             "pooled, with the exact Poisson interval of the count (✗: the interval lies below the target), and the "
             "commissionings (sequence and joint) whose diagnostics withhold the promise (a trend over the "
             "commissioning; for the reference monitors also a trend not ruled out over the target's run length). The "
             f"commissioning is {count} executions: a design that is right on average still gives about half the "
             "commissionings a shorter run length (docs/in-control.md measures that distribution); the guarantee "
             "is what makes most of them reach the target.", ""]
    figure_folder = os.path.splitext(os.path.basename(out))[0]
    figures = os.path.join(os.path.dirname(out), "figures", figure_folder)
    os.makedirs(figures, exist_ok=True)
    plot(runs, consecutive, os.path.join(figures, "designs.png"))
    lines += [f"![Run length ÷ target by design](figures/{figure_folder}/designs.png)", ""]
    lines += in_control_table(runs, consecutive) + [""]
    for a, target in enumerate(summary["plan"]["arl_targets"]):
        lines += [f"## Detection delay of the consecutive monitors at ARL₀ = {target:g}", "",
                  "Median delay in executions [quartiles] (runs detected within the horizon / runs) at each "
                  "design's thresholds, and at thresholds calibrated in hindsight to the target on the in-control "
                  "sequences: the delay an honest threshold would have if the design knew the in-control law.", ""]
        lines += delay_table(runs, consecutive, a) + [""]
    lines += ["## The reference monitors", "",
              "Their statistic follows the temperature, so it has no in-control run length to design for, and no "
              "design keeps a promise for them. The diagnostics withhold it where the commissioning sees a trend, or "
              "cannot rule out one that would lift the statistic past the drift's margin within the target's run "
              "length (docs/method.md, \"A level's trend over the promised run length\").", ""]
    lines += in_control_table(runs, reference) + [""]
    lines += ["## What it shows", "", "Consecutive monitors:"] + verdicts(runs, consecutive) + [""]
    with open(out, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
