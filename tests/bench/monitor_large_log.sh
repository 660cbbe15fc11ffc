#!/usr/bin/env bash
# Times `repmon monitor` on a generated log of 1.3 million rows and 16 columns (about 110 MB):
# 2,000 executions of 650 samples, an id column, a time column and 14 channels of which the
# monitor reads two (value, speed). Prints wall time and peak resident memory (GNU time).
# Usage: tests/bench/monitor_large_log.sh REPMON_EXE [WORK_DIR]
set -euo pipefail
exe="$1"
work="${2:-$(mktemp -d)}"
log="$work/large_log.csv"
if [[ ! -f "$log" ]]; then
  /usr/bin/python3 - "$log" <<'PY'
import sys
import numpy as np
rng = np.random.default_rng(7)
executions, samples, channels = 2000, 650, 14
with open(sys.argv[1], "w") as f:
    f.write("cycle,time," + ",".join(f"ch{k}" for k in range(channels)) + "\n")
    t = np.arange(samples) / 100.0
    for j in range(executions):
        speed = 2.0 * np.sin(2 * np.pi * t / t[-1])
        block = rng.normal(size=(samples, channels)).round(6)
        block[:, 0] = (0.3 * np.tanh(speed / 0.1) + 0.05 * speed + 0.01 * j / executions
                       + rng.normal(0, 0.02, samples)).round(6)
        block[:, 1] = speed.round(6)
        rows = np.column_stack([np.full(samples, j), t, block])
        np.savetxt(f, rows, delimiter=",", fmt=["%d", "%.2f", "%.6f", "%.6f"] + ["%.3f"] * (channels - 2))
PY
fi
echo "log: $(du -h "$log" | cut -f1), $(wc -l < "$log") lines"
/usr/bin/time -f "wall %e s, peak RSS %M kB" "$exe" monitor --input "$log" --value-column ch0 \
  --group-column cycle --speed-column ch1 --output "$work/monitor.csv"
