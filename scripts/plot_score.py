#!/usr/bin/python3
"""The alarms of a fleet against its labels: one band per stream, its executions in order, the
faulty ones shaded, each alarm a tick, the first alarm at or after the first fault marked.

Usage: plot_score.py OUT.png EXECUTIONS.csv [--streams N]
  EXECUTIONS.csv is what `repmon score --executions` wrote (stream, position, faulty, alarm,
  cusum). At most N streams are drawn (default 40), those with a fault first; the title says
  how many were left out.
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_streams(path):
    """{stream: [(position, faulty, alarm)]} in order of first appearance."""
    streams = {}
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        for row in reader:
            cells = dict(zip(header[1:], row[1:]))
            streams.setdefault(row[0], []).append(
                (int(cells["position"]), cells["faulty"] == "1", cells["alarm"] == "1"))
    return header[0], streams


def runs(flags):
    """(start, length) of each run of True in `flags`."""
    out, start = [], None
    for k, flag in enumerate(flags + [False]):
        if flag and start is None:
            start = k
        elif not flag and start is not None:
            out.append((start, k - start))
            start = None
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("out")
    parser.add_argument("executions")
    parser.add_argument("--streams", type=int, default=40)
    args = parser.parse_args()
    column, streams = read_streams(args.executions)
    names = sorted(streams, key=lambda s: not any(f for _, f, _ in streams[s]))[: args.streams]
    fig, axes = plt.subplots(figsize=(11, 1.4 + 0.32 * len(names)))
    labelled = set()

    def label(text):  # each legend entry once
        if text in labelled:
            return None
        labelled.add(text)
        return text

    for row, name in enumerate(names):
        executions = sorted(streams[name])
        faulty = [f for _, f, _ in executions]
        axes.broken_barh(runs(faulty), (row - 0.4, 0.8), color="#f4c7c3", label=label("faulty"))
        alarms = [p for p, _, a in executions if a]
        axes.plot(alarms, [row] * len(alarms), "|", color="#c0392b", markersize=9,
                  label=label("alarm"))
        first_fault = next((p for p, f, _ in executions if f), None)
        if first_fault is not None:
            detection = next((p for p in alarms if p >= first_fault), None)
            if detection is not None:
                axes.plot([detection], [row - 0.3], "v", color="black", markersize=5,
                          label=label("first alarm at or after the fault"))
    last = max((p for name in names for p, _, _ in streams[name]), default=0)
    axes.set_xlim(-0.5, last + 1.5)
    axes.set_yticks(range(len(names)), names)
    axes.invert_yaxis()
    axes.set_xlabel("execution (position in its stream)")
    axes.set_ylabel(column)
    left_out = len(streams) - len(names)
    axes.set_title(f"alarms against labels, {len(names)} streams"
                   + (f" ({left_out} more not drawn)" if left_out else ""))
    if labelled:
        axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
