#!/usr/bin/env bash
# Times `repmon monitor` on a generated log of 1.3 million rows and 16 columns (about 130 MB as
# CSV): 2,000 executions of 650 samples, an id column, a time column and 14 channels of which the
# monitor reads two (value, speed). The same log is then stored as gzip CSV (gzip -6), zstd CSV
# (zstd -3), an HDF5 group (h5py) and a folder of .npy columns (numpy), and each is monitored
# the same way: the outputs must be byte-identical to the CSV's. Prints, per form, the wall time
# and peak resident memory of the whole command (GNU time), best of RUNS runs (default 3).
# Usage: tests/bench/monitor_large_log.sh REPMON_EXE [WORK_DIR [RUNS]]
set -euo pipefail
exe="$1"
work="${2:-$(mktemp -d)}"
runs="${3:-3}"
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
# The other forms, from the CSV's cells (read back exactly: float_precision="round_trip").
if [[ ! -d "$work/large_log_npy" ]]; then
  gzip -6 -c "$log" > "$log.gz"
  if command -v zstd > /dev/null; then zstd -q -3 -c "$log" > "$log.zst"; fi
  /usr/bin/python3 - "$log" "$work" <<'PY'
import os, sys
import numpy as np
import pandas as pd
frame = pd.read_csv(sys.argv[1], float_precision="round_trip")
folder = os.path.join(sys.argv[2], "large_log_npy")
os.makedirs(folder)
for name in frame.columns:
    np.save(os.path.join(folder, name + ".npy"), frame[name].to_numpy())
try:
    import h5py
    with h5py.File(os.path.join(sys.argv[2], "large_log.h5"), "w") as f:
        group = f.create_group("log")
        for name in frame.columns:
            group[name] = frame[name].to_numpy()
except ImportError:
    print("no h5py: the HDF5 form is left out", file=sys.stderr)
PY
fi
echo "log: $(du -h "$log" | cut -f1), $(wc -l < "$log") lines"
inputs=("$log" "$log.gz")
[[ -f "$log.zst" ]] && inputs+=("$log.zst")
[[ -f "$work/large_log.h5" ]] && inputs+=("$work/large_log.h5:/log")
inputs+=("$work/large_log_npy")
status=0
for input in "${inputs[@]}"; do
  best=""
  for ((run = 0; run < runs; ++run)); do
    line=$(/usr/bin/time -f "%e %M" "$exe" monitor --input "$input" --value-column ch0 \
      --group-column cycle --speed-column ch1 --output "$work/monitor.out.csv" 2>&1 >/dev/null |
      tail -1)
    if [[ -z "$best" ]] || awk -v a="${line% *}" -v b="${best% *}" 'BEGIN{exit !(a < b)}'; then
      best="$line"
    fi
  done
  if [[ "$input" == "$log" ]]; then
    cp "$work/monitor.out.csv" "$work/monitor.csv"
  elif ! cmp -s "$work/monitor.out.csv" "$work/monitor.csv"; then
    echo "$input: output differs from the CSV's" >&2
    status=1
  fi
  printf '%-40s wall %6.2f s, peak RSS %7d kB\n' "$(basename "$input")" "${best% *}" "${best#* }"
done
exit $status
