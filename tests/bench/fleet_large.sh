#!/usr/bin/env bash
# Times `repmon monitor --stream-column` on a simulated fleet as the fleet issue sizes it:
# STREAMS streams x 100 executions x 500 samples (default 1,000 streams: 50 M rows), four columns
# (stream, execution, value, speed), the streams interleaved execution by execution, as a folder
# of .npy columns (numpy, seed 5). Prints wall time and peak resident memory (GNU time) for
# --threads 1 and 2, and checks that both wrote the same bytes.
# Usage: tests/bench/fleet_large.sh REPMON_EXE [WORK_DIR [STREAMS]]
set -euo pipefail
exe="$1"
work="${2:-$(mktemp -d)}"
streams="${3:-1000}"
log="$work/fleet_$streams"
mkdir -p "$work"
if [[ ! -d "$log" ]]; then
  /usr/bin/python3 - "$log" "$streams" <<'PY'
import os, sys
import numpy as np
folder, streams = sys.argv[1], int(sys.argv[2])
executions, samples = 100, 500
os.makedirs(folder)
rng = np.random.default_rng(5)
rows = streams * executions * samples
# Execution-major, then stream: every execution index has all streams' rows one after another.
execution = np.repeat(np.arange(executions, dtype=np.int32), streams * samples)
stream = np.tile(np.repeat(np.arange(streams, dtype=np.int32), samples), executions)
t = np.tile(np.linspace(0.0, 1.0, samples), streams * executions)
speed = 2.0 * np.sin(2.0 * np.pi * t)
wear = 0.002 * np.maximum(0, execution - 50) * (stream % 10 == 0)
value = 0.3 * np.tanh(speed / 0.1) + 0.05 * speed * (1.0 + wear) + rng.normal(0.0, 0.02, rows)
np.save(f"{folder}/stream.npy", stream)
np.save(f"{folder}/execution.npy", execution)
np.save(f"{folder}/tau.npy", value)
np.save(f"{folder}/speed.npy", speed)
PY
fi
printf '%-8s %10s %12s\n' threads seconds peak_MB
for threads in 1 2; do
  line=$(/usr/bin/time -f '%e %M' "$exe" monitor --input "$log" --stream-column stream \
    --value-column tau --group-column execution --speed-column speed --weighting sech-tanh \
    --nominal 20 --kappa 1 --threshold 0.01 --threads "$threads" \
    --output "$work/fleet_out_$threads.csv" 2>&1 >/dev/null | tail -1)
  read -r seconds kilobytes <<< "$line"
  printf '%-8s %10s %12d\n' "$threads" "$seconds" $((kilobytes / 1024))
done
cmp "$work/fleet_out_1.csv" "$work/fleet_out_2.csv" && echo "threads 1 and 2: the same bytes"
