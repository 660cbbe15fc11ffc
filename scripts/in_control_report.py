#!/usr/bin/python3
"""docs/in-control.md from an in-control study folder: per monitor, window length, design and ARL
target, the distribution of the conditional in-control ARL over the commissioning windows.

Usage: in_control_report.py RESULTS_DIR OUT.md
"""
import csv
import json
import os
import shutil
import sys
from collections import defaultdict

import numpy as np
from scipy import stats

DESIGNS = ("gamma", "resampled", "exchangeable", "guaranteed")
CLUSTER_REPLICATES = 10000
CLUSTER_SEED = 20261225


def load(folder, name):
    with open(os.path.join(folder, name)) as f:
        return json.load(f)


def number(value):
    return "∞" if value is None else f"{value:.0f}"


def cell(t):
    """Pooled run length [interval], median, 10th percentile and share of windows at the target;
    the windows whose promise the diagnostics withhold, where there are any."""
    if "pooled_run_length" not in t:
        return f"refused ({t['refused']}/{t['commissionings']})"
    withheld = f"; withheld {t['promise_withheld']}" if t["promise_withheld"] else ""
    pooled = (f"{number(t['pooled_run_length'])} [{number(t['pooled_run_length_lower'])}, "
              f"{number(t['pooled_run_length_upper'])}]")
    refused = f", {t['refused']} refused" if t["refused"] else ""
    return (f"{pooled}; {number(t['conditional_arl_median'])} / {number(t['conditional_arl_q10'])}; "
            f"{t['share_reaching_target']:.2f}{refused}{withheld}")


def share_interval(t, cluster, confidence=0.95):
    """The share of windows reaching the target with its exact (Clopper-Pearson) binomial interval,
    which takes the windows as independent, and in braces the percentile interval of a bootstrap
    over the sequences (`cluster`: per sequence, windows reaching the target and designed windows),
    which lets the windows of one sequence, sharing its conditions and held-out data, depend."""
    designed = t["commissionings"] - t["refused"]
    reached = round(t["share_reaching_target"] * designed)
    if (int(cluster[:, 0].sum()), int(cluster[:, 1].sum())) != (reached, designed):
        raise SystemExit("windows.csv and summary.json disagree on the windows reaching the target")
    tail = (1 - confidence) / 2
    low = stats.beta.ppf(tail, reached, designed - reached + 1) if reached > 0 else 0.0
    high = stats.beta.ppf(1 - tail, reached + 1, designed - reached) if reached < designed else 1.0
    draws = np.random.default_rng(CLUSTER_SEED).integers(
        0, len(cluster), size=(CLUSTER_REPLICATES, len(cluster)))
    shares = cluster[draws, 0].sum(axis=1) / np.maximum(cluster[draws, 1].sum(axis=1), 1)
    cluster_low, cluster_high = np.quantile(shares, [tail, 1 - tail])
    return (f"{t['share_reaching_target']:.2f} [{low:.2f}, {high:.2f}] "
            f"{{{cluster_low:.2f}, {cluster_high:.2f}}}")


def windows_by_sequence(folder):
    """Per monitor, window length, design and target: an array of (windows reaching the target,
    designed windows) per sequence, from windows.csv (a window's CARL is its held-out executions
    per false alarm, as the study measures it)."""
    counts = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    with open(os.path.join(folder, "windows.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["threshold"] in ("", "nan"):
                continue
            target = float(row["arl_target"])
            alarms = int(row["false_alarms"])
            carl = int(row["steps"]) / alarms if alarms > 0 else float("inf")
            key = (row["monitor"], int(row["commissioning"]), row["design"], target)
            per_sequence = counts[key][int(row["sequence"])]
            per_sequence[0] += carl >= target
            per_sequence[1] += 1
    return {key: np.array([per_sequence[s] for s in sorted(per_sequence)])
            for key, per_sequence in counts.items()}


def window_table(summary, length):
    targets = summary["plan"]["arl_targets"]
    header = "| monitor | flagged | design | " + " | ".join(f"ARL₀ = {t:g}" for t in targets) + " |"
    lines = [header, "|" + "---|" * (3 + len(targets))]
    for name, monitor in summary["monitors"].items():
        entry = next(w for w in monitor["windows"] if w["commissioning"] == length)
        first = True
        for design in DESIGNS:
            if design not in entry:
                continue
            flagged = f"{entry['flagged']}/{entry['commissionings']}" if first else ""
            label = f"**{name}**" if first and name.startswith("hellinger") else (name if first else "")
            cells = " | ".join(cell(t) for t in entry[design])
            lines.append(f"| {label} | {flagged} | {design} | {cells} |")
            first = False
    return lines


def verdicts(summary, lengths, clusters):
    lines = []
    targets = summary["plan"]["arl_targets"]
    consecutive = {n: m for n, m in summary["monitors"].items() if m["statistic"] == "consecutive"}
    for length in lengths:
        for design in DESIGNS:
            parts = []
            for name, monitor in consecutive.items():
                entry = next(w for w in monitor["windows"] if w["commissioning"] == length)
                if design not in entry:
                    continue
                for a, target in enumerate(targets):
                    t = entry[design][a]
                    if "pooled_run_length" not in t:
                        continue
                    ratio = (t["pooled_run_length"] or float("inf")) / target
                    cluster = clusters[(name, length, design, float(target))]
                    parts.append(f"`{name}` {ratio:.2f}× / {share_interval(t, cluster)} at {target:g}")
            if parts:
                lines.append(f"- {length} executions, {design}: pooled run length over target / share of "
                             "windows reaching it [95 % binomial interval] {95 % bootstrap interval over "
                             "the sequences}: " + "; ".join(parts) + ".")
    references = {n: m for n, m in summary["monitors"].items() if m["statistic"] == "reference"}
    for length in lengths:
        flagged = [f"`{n}` {w['statistic_trends']}/{w['commissionings']}" for n, m in references.items()
                   for w in m["windows"] if w["commissioning"] == length]
        lines.append(f"- reference monitors whose statistic trends over the {length}-execution windows: "
                     + ", ".join(flagged) + ".")
        for a, target in enumerate(targets):
            withheld = [f"`{n}` {w['resampled'][a]['promise_withheld']}/{w['commissionings']}"
                        for n, m in references.items() for w in m["windows"]
                        if w["commissioning"] == length and "promise_withheld" in w["resampled"][a]]
            lines.append(f"- reference monitors whose promise of {target:g} the diagnostics withhold on "
                         f"{length}-execution windows (a trend, or one not ruled out over the target's run "
                         "length; resampled design): " + ", ".join(withheld) + ".")
    return lines


def main():
    folder, out = sys.argv[1], sys.argv[2]
    figure_folder = os.path.splitext(os.path.basename(out))[0]
    figures = os.path.join(os.path.dirname(out), "figures", figure_folder)
    os.makedirs(figures, exist_ok=True)
    shutil.copy(os.path.join(folder, "in_control.png"), os.path.join(figures, "in-control.png"))
    summary = load(folder, "summary.json")
    config = load(folder, "config.resolved.json")
    plan = summary["plan"]
    lengths = [w["commissioning"] for w in next(iter(summary["monitors"].values()))["windows"]]
    lines = ["# In-control run length of the threshold designs", "",
             "Generated by `scripts/reproduce.sh` from `" + os.path.relpath(folder, os.path.dirname(out)) +
             "` (`scripts/in_control_report.py`); the method is in `docs/method.md` (\"Thresholds that keep "
             "their promise\").", "",
             f"{plan['sequences']} fault-free sequences of {plan['executions']} executions, one every "
             f"{config['temperature_profile']['cycle_time']:g} s, at the alarms study's temperature (a warm-up "
             f"of {config['temperature_profile']['warmup_rise']:g} °C and ±"
             f"{config['temperature_profile']['daily_amplitude']:g} °C over the day, each sequence starting at "
             f"a random hour). The first {plan['settle']} executions of each (the warm-up) are left out; from "
             f"there each sequence is cut into {plan['windows']} windows per length ("
             + " and ".join(str(n) for n in lengths) + " executions) one after another. On each window every "
             "monitor designs its drift (κ = " + f"{config['kappa']:g}" + ") and threshold by each design, "
             "and its CUSUM, restarted after each alarm, runs on the other sequences: "
             f"{plan['held_out_steps_per_window']} held-out executions per window, whose executions per alarm "
             "estimate that commissioning's conditional in-control ARL (CARL). Both joints are monitored, so "
             "each monitor has twice as many commissionings as windows. Near the target a CARL rests on "
             f"about {plan['held_out_steps_per_window'] / max(plan['arl_targets']):.0f} run lengths at ARL₀ = "
             f"{max(plan['arl_targets']):g} (a relative error of about "
             f"{(max(plan['arl_targets']) / plan['held_out_steps_per_window']) ** 0.5:.0%}), "
             f"{plan['held_out_steps_per_window'] / min(plan['arl_targets']):.0f} at {min(plan['arl_targets']):g}: "
             "fewer than 100 would misclassify the windows near the target and pull the shares toward one half.",
             "",
             "Designs: `gamma` takes the commissioning statistics as i.i.d. draws of a fitted gamma law (the "
             "paper's reading, the alarms study's designed thresholds); `resampled` (the default of `repmon "
             "monitor`) simulates the CUSUM on streams of resampled commissioning executions, each successor "
             "drawn within the neighbourhood the commissioning's distances allow (consecutive statistics), or "
             "of resampled values (reference statistics); `exchangeable` draws every successor among all the "
             "commissioning executions; `guaranteed` adds to that the Gandy–Kvaløy bootstrap adjustment for a "
             f"probability of {config['arl_guarantee']:g} that the CARL reaches the target (short windows, "
             "consecutive monitors). The tables are results only; docs/method.md says what they mean.", "",
             "![Each commissioning's CARL by design](figures/" + figure_folder + "/in-control.png)", ""]
    for length in lengths:
        lines += [f"## Commissioning of {length} executions", "",
                  "Per design and target: the pooled run length (held-out executions per false alarm over all "
                  "windows) [its exact Poisson interval]; the median / 10th percentile of the windows' CARL; the "
                  "share of windows whose CARL reaches the target; withheld: the windows whose promise the "
                  "diagnostics withhold (reference monitors: a trend, or a slope bound that would lift the "
                  "statistic past the drift's margin within the target's run length; every monitor: a trend in its "
                  "statistic). Flagged: windows where "
                  "the statistic or the distances to the first execution trend.",
                  ""] + window_table(summary, length) + [""]
    lines += ["## What it shows", "",
              "The binomial interval takes the windows as independent. The windows of one sequence share "
              "its temperature and its held-out executions, so the braces also give the percentile "
              f"interval of a bootstrap that draws whole sequences ({CLUSTER_REPLICATES:,} replicates, seed "
              f"{CLUSTER_SEED}); with only {plan['sequences']} sequences to draw it is itself approximate, "
              "and at a share of 0 or 1 it has nothing to vary: there only the binomial interval speaks.",
              ""] + verdicts(summary, lengths, windows_by_sequence(folder)) + [""]
    with open(out, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
