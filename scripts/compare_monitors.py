#!/usr/bin/python3
"""Two `repmon` programs against each other on random logs: the same `monitor` run on each, the
exit codes, output tables and summaries compared byte for byte. For a change that must not alter
what `monitor` says (the block reader against the whole-log reader at cbca019, say): the logs
have one or three streams (one quoted), interleaved cycle by cycle or row by row, cycle labels
that restart per stream, tasks alternating or drawn, missing cells, executions of 0 to 2 samples
or without spread; the runs draw --skip, --nominal, --missing, --on-degenerate, --keep, --where,
--task-column, a weighting, a restart after alarms, a given or designed threshold, threads and,
for the second program, --block-rows.

Usage: compare_monitors.py FIRST_REPMON SECOND_REPMON WORK_DIR [CASES [SEED]]
A refusal's message may differ where a log has several faults (one program may meet another
first); those are counted, not failed. Exits 1 when any case differs.
"""
import os
import random
import subprocess
import sys


def random_log(rng, streams):
    names = ["A", "B,2", "C"][:max(streams, 1)]
    missing = rng.choice([0.0, 0.0, 0.004])  # a log with missing cells, one in three
    rows = []
    for j in range(rng.randint(8, 40)):
        for s, name in enumerate(names):
            if streams and rng.random() < 0.1:
                continue  # this stream misses this cycle
            label = str(j + 1) if rng.random() < 0.9 else "x%d" % j
            count = rng.randint(1, 25) if rng.random() > 0.02 else rng.randint(0, 2)
            constant = rng.random() < 0.02
            task = rng.choice("PQ") if rng.random() < 0.3 else "PQ"[j % 2]
            for i in range(count):
                value = 1.5 if constant else rng.gauss(0.1 * s + (0.05 * j if s == 1 else 0), 1.0)
                cell = "NA" if rng.random() < missing else repr(value)
                rows.append((name, label, cell, repr(rng.uniform(-2, 2)), "k%d" % (j % 3),
                             "p%d" % (i % 2), task))
    if streams and rng.random() < 0.5:  # row by row, the streams in random turns
        queues = {}
        for row in rows:
            queues.setdefault(row[0], []).append(row)
        lists, rows = list(queues.values()), []
        while any(lists):
            pick = rng.choice([q for q in lists if q])
            rows.append(pick.pop(0))
    text = "robot,cycle,y,speed,keep,phase,task\n"
    for row in rows:
        text += ",".join('"B,2"' if cell == "B,2" else cell for cell in row) + "\n"
    return text


def random_flags(rng, streams):
    flags = ["--value-column", "y", "--group-column", "cycle", "--nominal",
             str(rng.choice([3, 4, 6])), "--skip", str(rng.choice([0, 0, 1, 2]))]
    if streams:
        flags += ["--stream-column", "robot", "--on-short-stream", rng.choice(["skip", "error"]),
                  "--threads", rng.choice(["1", "2"])]
    for flag, chance in ((["--missing", "skip"], 0.5), (["--on-degenerate", "skip"], 0.5),
                         (["--keep", "keep"], 0.5), (["--where", "phase=p0"], 0.3),
                         (["--speed-column", "speed", "--weighting", "sech-tanh"], 0.3),
                         (["--reset-after-alarm"], 0.3), (["--task-column", "task"], 0.4)):
        if rng.random() < chance:
            flags += flag
    threshold = rng.random()
    if threshold < 0.3:
        flags += ["--arl", "50", "--kappa", "0.5", "--design-paths", "400"]
    elif threshold < 0.8:
        flags += ["--threshold", "0.2", "--kappa", str(rng.choice([0.5, 1, 3]))]
    return flags


def run(program, args, summary):
    done = subprocess.run([program] + args + ["--summary", summary], capture_output=True,
                          text=True)
    text = ""
    if done.returncode == 0:
        with open(summary) as f:
            text = f.read()
    if os.path.exists(summary):
        os.remove(summary)
    return done.returncode, done.stdout, text, done.stderr.strip()


def main():
    first, second, work = sys.argv[1:4]
    cases = int(sys.argv[4]) if len(sys.argv) > 4 else 100
    rng = random.Random(int(sys.argv[5]) if len(sys.argv) > 5 else 1)
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log.csv")
    differing, refused, other_message, with_tasks = 0, 0, 0, 0
    for case in range(cases):
        streams = rng.choice([0, 1, 3])
        with open(log, "w") as f:
            f.write(random_log(rng, streams))
        args = ["monitor", "--input", log] + random_flags(rng, streams)
        blocks = ["--block-rows", str(rng.choice([1, 5, 64, 100000]))]
        a = run(first, args, os.path.join(work, "first.json"))
        b = run(second, args + blocks, os.path.join(work, "second.json"))
        refused += a[0] != 0
        with_tasks += a[0] == 0 and "--task-column" in args
        other_message += a[0] != 0 and a[:3] == b[:3] and a[3] != b[3]
        if a[:3] != b[:3]:
            differing += 1
            os.replace(log, os.path.join(work, "case%d.csv" % case))
            print("case %d differs: %s %s" % (case, " ".join(args), " ".join(blocks)))
            print("  first: exit %d %s\n  second: exit %d %s" % (a[0], a[3][:300], b[0], b[3][:300]))
    print("%d cases (%d monitored with tasks), %d refused by both (%d with another message), "
          "%d differing" % (cases, with_tasks, refused, other_message, differing))
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
