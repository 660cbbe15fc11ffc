#!/usr/bin/python3
"""Writes the report of the alarms study from its folder: the measured in-control run length of
every monitor against its target, the detection delays of the step and the Eq. 9 faults, which
joint alarms first, and whether the warm-up is mistaken for wear.

Usage: alarms_report.py STUDY_DIR REPORT.md
"""
import csv
import json
import math
import os
import random
import shutil
import statistics
import sys

PAPERS = ("hellinger_raw_consecutive", "hellinger_weighted_consecutive")


def load(folder, name):
    with open(os.path.join(folder, name)) as f:
        return json.load(f)


def fmt(x, digits=0):
    return "—" if x is None else f"{x:.{digits}f}"


def run_length(entry):
    rl = entry["run_length"]
    if rl is None:
        return f"> {entry['steps']} (0 alarms; ≥ {fmt(entry['run_length_lower'])})"
    upper = "∞" if entry["run_length_upper"] is None else fmt(entry["run_length_upper"])
    return f"{fmt(rl)} [{fmt(entry['run_length_lower'])}, {upper}]"


def holds(entry, target):
    """The measured run length is not below its target: its interval reaches the target."""
    upper = entry["run_length_upper"]
    return upper is None or upper >= target


def commissioning_window(summary, config):
    """(first, count): the executions of a sequence its monitors commission on."""
    return config.get("commissioning_start", 0), summary["plan"]["commissioning"]


def design_text(config):
    """How the thresholds were designed, in words."""
    if config["arl_method"] != "resampled":
        return f"from the {config['arl_method']} model of the commissioning statistics"
    text = "by simulating in-control streams that resample the commissioning executions, see docs/method.md"
    if config.get("arl_guarantee", 0) > 0:
        text += (f", the consecutive monitors' thresholds raised by the Gandy–Kvaløy bootstrap to reach "
                 f"the target with probability {config['arl_guarantee']:g}")
    return text


def setup_text(summary, config):
    plan, t = summary["plan"], config["temperature_profile"]
    hours = plan["executions"] * t["cycle_time"] / 3600
    first, count = commissioning_window(summary, config)
    where = (f"a sequence's first {count} executions" if first == 0 else
             f"{count} executions of a sequence from execution {first} on"
             + (", past the warm-up," if first >= plan["warmup_end"] else ",") + " the executions before left unmonitored")
    return [
        f"{plan['sequences']} fault-free sequences of {plan['executions']} executions of the task, one every "
        f"{t['cycle_time']:g} s ({hours:.1f} h each), at a temperature that rises from {t['ambient']:g} °C by "
        f"{t['warmup_rise']:g} °C with a time constant of {t['warmup_time_constant'] / 3600:g} h and swings "
        f"±{t['daily_amplitude']:g} °C over the day (each sequence starts at a random hour within "
        f"{config['start_time_spread'] / 3600:g} h of {t['start_time'] / 3600:g}:00). Every monitor commissions "
        f"itself on {where} (references from the first half; drift "
        f"ν = μ + {config['kappa']:g}σ and the threshold for each in-control average run length ARL₀ "
        f"{design_text(config)}) and then runs a CUSUM that restarts after each alarm."
        + (" The paper's κ = 3 is not used: a gamma-like statistic exceeds a drift three sds above its mean so "
           "rarely that the CUSUM's run length at a threshold of 0 can exceed 200 (251 executions for one "
           "monitor of the quick variant), and the design then refuses the target." if config["kappa"] != 3
           else ""),
        "",
        f"On each sequence, for each fault size ({', '.join(f'{w:g}' for w in plan['fault_sizes'])}) a wear step "
        f"and an Eq. 9 profile (midpoint {config['fault_profile']['jm']:g} executions after the onset) start at "
        f"a random execution from {config['earliest_onset']} on, on joint 1 or joint 2 at random, and "
        f"{plan['horizon']} executions are simulated from the onset with the random streams and temperatures of "
        "the fault-free executions they replace: a fault run differs from its sequence by the wear alone. The "
        f"delay is the number of executions from the onset to the first alarm on the worn joint (0: at the onset "
        f"execution); none within {plan['horizon']} executions counts as undetected. Executions before "
        f"{plan['warmup_end']} (three warm-up time constants) count as the warm-up.",
        "",
        "Monitors: the paper's CUSUM on consecutive Hellinger distances of raw and weighted torque "
        "(`…_consecutive`), the same on the benchmark's best baselines (total variation of weighted torque, the "
        "speed-binned mean torque by a Mahalanobis distance), and each of them on the distance to the "
        "commissioning reference instead (`…_reference`), a level that a step changes for good.",
    ]


def in_control_table(summary):
    targets = summary["plan"]["arl_targets"]
    head = "| monitor | " + " | ".join(f"run length at ARL₀ = {a:g} [95 %] | calibration scale"
                                      for a in targets) + " | warm-up false alarms joint 1 / joint 2 |"
    lines = [head, "|---" * (2 * len(targets) + 2) + "|"]
    for name, m in summary["monitors"].items():
        cells = []
        for entry in m["arl"]:
            designed = entry["designed"]
            mark = "" if holds(designed["in_control"], entry["arl_target"]) else " ✗"
            scale = entry["calibrated"]["threshold_scale"]
            cells.append(run_length(designed["in_control"]) + mark)
            cells.append(" / ".join(f"{x:.2f}" for x in scale))
        first = m["arl"][0]["designed"]
        warm = (f"{first['in_control_joint_1']['warmup_false_alarms']} / "
                f"{first['in_control_joint_2']['warmup_false_alarms']} of "
                f"{first['in_control_joint_1']['warmup_steps']} each")
        bold = "**" if name in PAPERS else ""
        lines.append(f"| {bold}{name}{bold} | " + " | ".join(cells) + f" | {warm} |")
    return lines


def delay_cell(d):
    if d["median"] is None:
        return f"> horizon ({d['detected']}/{d['runs']})"
    return f"{fmt(d['median'])} [{fmt(d['q25'])}–{fmt(d['q75'], 0) if d['q75'] is not None else '>'}] " \
           f"({d['detected']}/{d['runs']})"


def delay_table(summary, shape, a, kind):
    sizes = summary["plan"]["fault_sizes"]
    lines = ["| monitor | " + " | ".join(f"wc {w:g}" for w in sizes) + " |", "|---" * (len(sizes) + 1) + "|"]
    for name, m in summary["monitors"].items():
        bold = "**" if name in PAPERS else ""
        lines.append(f"| {bold}{name}{bold} | " +
                     " | ".join(delay_cell(d) for d in m["arl"][a][kind]["delays_" + shape]) + " |")
    return lines


def isolation_table(summary, a):
    lines = ["| monitor | joint 1 worn: 1st / 2nd / both / neither | joint 2 worn: 1st / 2nd / both / neither | "
             "named right |", "|---|---|---|---|"]
    for name, m in summary["monitors"].items():
        iso = m["arl"][a]["calibrated"]["isolation"]
        rows, right, total = [], 0, 0
        for q, key in ((0, "joint 1"), (1, "joint 2")):
            r = iso[key]
            counts = [r["joint_1_first"], r["joint_2_first"], r["both_at_once"], r["neither"]]
            rows.append(" / ".join(str(c) for c in counts))
            right += counts[q]
            total += sum(counts)
        lines.append(f"| {name} | {rows[0]} | {rows[1]} | {right}/{total} |")
    return lines


def read_series(folder):
    """{(monitor, joint): {sequence: [statistic per execution, None where it has none]}}."""
    with open(os.path.join(folder, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for column in rows[0]:
        if column in ("sequence", "execution"):
            continue
        name, joint = column.rsplit("_joint", 1)
        series = out.setdefault((name, int(joint)), {})
        for r in rows:
            v = float(r[column])
            series.setdefault(int(r["sequence"]), []).append(None if math.isnan(v) else v)
    return out


def read_designs(folder):
    with open(os.path.join(folder, "designs.csv")) as f:
        return {(r["monitor"], int(r["joint"]), float(r["arl_target"]), int(r["sequence"])):
                (float(r["drift"]), float(r["threshold"])) for r in csv.DictReader(f)}


def cusum_alarms(values, drift, threshold):
    g, alarms = 0.0, 0
    for s in values:
        g = max(0.0, g + s - drift)
        if g > threshold:
            alarms, g = alarms + 1, 0.0
    return alarms


def lag1(values):
    m = statistics.fmean(values)
    num = sum((a - m) * (b - m) for a, b in zip(values, values[1:]))
    den = sum((a - m) ** 2 for a in values)
    return num / den if den > 0 else float("nan")


def diagnosis_table(folder, summary):
    """Per monitor: how its statistic after the commissioning compares with the commissioning's,
    its serial correlation, and the false alarms at the first ARL target with the monitored values
    in their order and shuffled within each sequence (same thresholds)."""
    first, n = commissioning_window(summary, load(folder, "config.resolved.json"))
    target = summary["plan"]["arl_targets"][0]
    series, designs = read_series(folder), read_designs(folder)
    shuffle = random.Random(2012)
    found = {}
    lines = ["| monitor | mean after / during | sd after / during | lag-1 autocorrelation after | "
             f"share above ν during / after | false alarms at ARL₀ = {target:g}: in order / shuffled |",
             "|---|---|---|---|---|---|"]
    for name in summary["monitors"]:
        before, after, rho, above_before, above_after, alarms, shuffled = [], [], [], [], [], 0, 0
        for joint in (1, 2):
            for seq, values in series[(name, joint)].items():
                drift, threshold = designs[(name, joint, target, seq)]
                nominal = [v for v in values[first:first + n] if v is not None]
                monitored = values[first + n:]
                before += nominal
                after += monitored
                rho.append(lag1(monitored))
                above_before += [v > drift for v in nominal]
                above_after += [v > drift for v in monitored]
                alarms += cusum_alarms(monitored, drift, threshold)
                mixed = monitored[:]
                shuffle.shuffle(mixed)
                shuffled += cusum_alarms(mixed, drift, threshold)
        share = lambda flags: sum(flags) / len(flags)
        expected = len(after) / target
        found[name] = {"mean_ratio": statistics.fmean(after) / statistics.fmean(before),
                       "above": (share(above_before), share(above_after)),
                       "dependence_share": (alarms - shuffled) / (alarms - expected) if alarms > expected else None}
        lines.append(
            f"| {name} | {statistics.fmean(after) / statistics.fmean(before):.2f} | "
            f"{statistics.stdev(after) / statistics.stdev(before):.2f} | {statistics.fmean(rho):.2f} | "
            f"{share(above_before):.3f} / {share(above_after):.3f} | {alarms} / {shuffled} |")
    return lines, found


def diagnosis_verdicts(found, summary):
    """What the diagnosis table says, per kind of statistic."""
    lines = []
    target = summary["plan"]["arl_targets"][0]
    for kind in ("consecutive", "reference"):
        names = [n for n in found if n.endswith(kind)]
        ratios = [found[n]["mean_ratio"] for n in names]
        shares = [found[n]["dependence_share"] for n in names if found[n]["dependence_share"] is not None]
        after = [found[n]["above"][1] for n in names]
        before = [found[n]["above"][0] for n in names]
        text = (f"- {kind} statistics: after the commissioning their mean is {min(ratios):.2f}–{max(ratios):.2f} "
                f"times the commissioning's and {min(after):.2f}–{max(after):.2f} of them lie above ν "
                f"(during it {min(before):.2f}–{max(before):.2f})")
        if shares:
            text += (f"; at ARL₀ = {target:g}, shuffling them removes {100 * min(shares):.0f}–{100 * max(shares):.0f} % "
                     "of the false alarms beyond the target's count (the part that goes with their serial dependence; "
                     "the rest goes with the law they have after the commissioning, and with thresholds designed "
                     f"from {summary['plan']['commissioning']} executions)")
        lines.append(text + ".")
    return lines


def temperature_departures(folder, first, commissioning):
    """{(sequence, execution): the temperature minus its mean over the sequence's commissioning,
    executions first .. first + commissioning - 1}."""
    with open(os.path.join(folder, "temperature.csv")) as f:
        rows = list(csv.DictReader(f))
    by_sequence = {}
    for r in rows:
        by_sequence.setdefault(int(float(r["sequence"])), []).append(float(r["temperature"]))
    out = {}
    for seq, temps in by_sequence.items():
        base = statistics.fmean(temps[first:first + commissioning])
        for j, t in enumerate(temps):
            out[(seq, j)] = t - base
    return out


def false_alarms_by_departure(folder, summary):
    """Per monitor and joint, false alarms per 1,000 monitored executions at the first ARL target
    in four bins of the temperature's departure from its commissioning mean (the quartiles of the
    departures of all monitored executions)."""
    first, n = commissioning_window(summary, load(folder, "config.resolved.json"))
    target = summary["plan"]["arl_targets"][0]
    departure = temperature_departures(folder, first, n)
    monitored = [(seq, j) for (seq, j) in departure if j >= first + n]
    ordered = sorted(departure[k] for k in monitored)
    edges = [ordered[len(ordered) * q // 4] for q in (1, 2, 3)]
    bin_of = lambda d: sum(d >= e for e in edges)
    exposure = [0] * 4
    for k in monitored:
        exposure[bin_of(departure[k])] += 1
    counts = {}
    with open(os.path.join(folder, "false_alarms.csv")) as f:
        for r in csv.DictReader(f):
            if float(r["arl_target"]) != target or r["thresholds"] != "designed":
                continue
            key = (r["monitor"], int(r["joint"]))
            counts.setdefault(key, [0] * 4)[bin_of(departure[(int(r["sequence"]), int(r["execution"]))])] += 1
    labels = [f"< {edges[0]:.1f}", f"{edges[0]:.1f}–{edges[1]:.1f}", f"{edges[1]:.1f}–{edges[2]:.1f}",
              f"≥ {edges[2]:.1f}"]
    rates = {key: [1000 * c / e for c, e in zip(cs, exposure)] for key, cs in counts.items()}
    return labels, rates, counts, exposure


def departure_table(labels, rates, summary):
    lines = ["| monitor | joint | " + " | ".join(f"ΔT {l} °C" for l in labels) + " |",
             "|---|---|" + "---|" * len(labels)]
    for name in summary["monitors"]:
        for joint in (1, 2):
            r = rates.get((name, joint), [0.0] * len(labels))
            lines.append(f"| {name} | {joint} | " + " | ".join(f"{x:.0f}" for x in r) + " |")
    return lines


def temperature_verdicts(rates, counts, exposure, summary):
    """A monitor mistakes the temperature for wear on a joint when its false alarms in the highest
    quarter of the departure outnumber those in the lowest beyond chance: given both quarters'
    alarms, the exact binomial test of the highest quarter's share (p < 0.01)."""
    lines = []
    for name in summary["monitors"]:
        found = []
        for q in (1, 2):
            c = counts.get((name, q), [0, 0, 0, 0])
            n = c[0] + c[-1]
            if n and binomial_upper_tail(c[-1], n, exposure[-1] / (exposure[0] + exposure[-1])) < 0.01:
                found.append(f"joint {q}: {rates[(name, q)][0]:.0f} → {rates[(name, q)][-1]:.0f} per 1,000")
        if found:
            lines.append(f"- `{name}` mistakes the temperature for wear: its false alarms grow with the "
                         f"temperature's departure from the commissioning (lowest to highest quarter; "
                         + "; ".join(found) + ").")
    if not lines:
        lines.append("- No monitor's false alarms are more frequent in the highest quarter of the temperature's "
                     "departure from its commissioning than in the lowest (exact binomial test, p < 0.01).")
    return lines


def best_delays(summary, a, shape):
    """Per fault size, the monitor with the smallest median delay at the calibrated thresholds
    (ties: more runs detected), and where the paper's weighted monitor stands."""
    out = []
    for k, w in enumerate(summary["plan"]["fault_sizes"]):
        ranked = []
        for name, m in summary["monitors"].items():
            d = m["arl"][a]["calibrated"]["delays_" + shape][k]
            ranked.append((math.inf if d["median"] is None else d["median"], -d["detected"], name))
        ranked.sort()
        median, detected, name = ranked[0]
        paper = next(r for r in ranked if r[2] == "hellinger_weighted_consecutive")
        where = f"`{name}` ({'beyond the horizon' if math.isinf(median) else f'{median:g}'}, {-detected} detected)"
        if name != paper[2]:
            pm = "beyond the horizon" if math.isinf(paper[0]) else f"{paper[0]:g}"
            where += f", the paper's weighted monitor {pm} ({-paper[1]} detected, rank {ranked.index(paper) + 1})"
        out.append(f"wc {w:g}: {where}")
    return out


def verdicts(summary):
    lines = []
    targets = summary["plan"]["arl_targets"]
    monitors = summary["monitors"]
    for a, target in enumerate(targets):
        ok = [n for n, m in monitors.items() if holds(m["arl"][a]["designed"]["in_control"], target)]
        rls = sorted((m["arl"][a]["designed"]["in_control"]["run_length"] or math.inf, n) for n, m in monitors.items())
        lines.append(f"- ARL₀ = {target:g}: at the designed thresholds the measured run length reaches its target for "
                     f"{len(ok)} of {len(monitors)} monitors; the longest is `{rls[-1][1]}`'s ({rls[-1][0]:.0f}), "
                     f"the shortest `{rls[0][1]}`'s ({rls[0][0]:.0f}).")
        for shape in ("step", "profile"):
            lines.append(f"  - {shape}, at thresholds calibrated to the target, smallest median delay: "
                         + "; ".join(best_delays(summary, a, shape)) + ".")
        right = sorted(((sum(m["arl"][a]["calibrated"]["isolation"][f"joint {q}"][f"joint_{q}_first"] for q in (1, 2)), n)
                        for n, m in monitors.items()), reverse=True)
        runs = sum(sum(r.values()) for r in next(iter(monitors.values()))["arl"][a]["calibrated"]["isolation"].values())
        lines.append(f"  - isolation (calibrated): `{right[0][1]}` names the worn joint first in {right[0][0]} of "
                     f"{runs} runs; the paper's weighted monitor in "
                     f"{next(c for c, n in right if n == 'hellinger_weighted_consecutive')}.")
    return lines


def binomial_upper_tail(k, n, p):
    """P(X >= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(k, n + 1))


def main():
    folder, out = sys.argv[1], sys.argv[2]
    figure_folder = os.path.splitext(os.path.basename(out))[0]
    figures = os.path.join(os.path.dirname(out), "figures", figure_folder)
    os.makedirs(figures, exist_ok=True)
    shutil.copy(os.path.join(folder, "alarms.png"), os.path.join(figures, "alarms.png"))
    summary = load(folder, "summary.json")
    config = load(folder, "config.resolved.json")
    targets = summary["plan"]["arl_targets"]
    lines = ["# Alarms: run lengths, detection delays and isolation", "",
             "Generated by `scripts/reproduce.sh` from `" + os.path.relpath(folder, os.path.dirname(out)) +
             "` (`scripts/alarms_report.py`). The paper leaves alarm generation and isolation open; this study "
             "measures them on the simulated robot.", ""]
    lines += setup_text(summary, config) + [
        "", f"![Median delay against fault size, and the measured in-control run lengths]"
        f"(figures/{figure_folder}/alarms.png)", ""]
    lines += ["## In-control run length", "",
              "Monitored executions per false alarm after the commissioning at the designed thresholds, both joints "
              "pooled, with the exact Poisson interval of the count (✗: the interval lies below the target), and "
              "per joint the factor the designed thresholds need to meet the target on these sequences.", ""]
    lines += in_control_table(summary) + [""]
    for a, target in enumerate(targets):
        lines += [f"## Detection delay at ARL₀ = {target:g}", "",
                  "Median delay in executions [quartiles] (runs detected within the horizon / runs), at the "
                  "thresholds calibrated to the target (each joint's designed thresholds scaled so that the "
                  "in-control sequences give at most one false alarm per target's worth of executions: the same "
                  "false-alarm budget for every monitor), then at the designed thresholds.", ""]
        for kind in ("calibrated", "designed"):
            for shape, title in (("step", "Wear step"), ("profile", "Eq. 9 profile")):
                lines += [f"### {title}, {kind} thresholds", ""] + delay_table(summary, shape, a, kind) + [""]
    for a, target in enumerate(targets):
        lines += [f"## Isolation at ARL₀ = {target:g}", "",
                  "Which joint's CUSUM alarms first after the onset, by the joint that wears (calibrated "
                  "thresholds).", ""]
        lines += isolation_table(summary, a) + [""]
    premise = ("The resampled design keeps the consecutive statistics' dependence (two increments sharing an "
               "execution) but presumes the monitored executions are like the commissioning's; the reference "
               "statistics it takes as independent draws." if config["arl_method"] == "resampled" else
               "The thresholds are designed as if the monitored statistics were independent draws from the law of "
               "the commissioning statistics.")
    lines += ["## Why the measured run lengths differ from their targets", "",
              premise + " Below, per monitor (both joints, every sequence): the monitored "
              "statistics' mean and sd against the commissioning's, their lag-1 autocorrelation, the share above "
              "the drift ν, and the false alarms at the first target recounted (a CUSUM in Python on "
              "`statistics.csv` with the thresholds of `designs.csv`) with the values in their order and shuffled "
              "within each sequence, which removes the serial dependence but keeps the law.", ""]
    table, found = diagnosis_table(folder, summary)
    lines += table + [""]
    labels, rates, counts, exposure = false_alarms_by_departure(folder, summary)
    lines += ["## Is the temperature mistaken for wear?", "",
              f"False alarms per 1,000 monitored executions at ARL₀ = {targets[0]:g}, per joint, in the four "
              "quarters of the temperature's departure ΔT from its mean over the sequence's commissioning "
              "(warm-up and day together).", ""]
    lines += departure_table(labels, rates, summary) + [""]
    lines += ["## What it shows", ""] + verdicts(summary) + diagnosis_verdicts(found, summary) + \
        temperature_verdicts(rates, counts, exposure, summary) + [""]
    with open(out, "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
