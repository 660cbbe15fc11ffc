#!/usr/bin/env bash
# Peak resident memory and wall time of `repmon monitor` against the number of executions, to
# show what the memory grows with: logs of 20 samples per execution (two columns, execution and
# value, as a folder of .npy columns: the smallest table repmon reads) for each count given
# (default 10,000, 100,000 and 1,000,000 executions), monitored on the commissioning grid (the
# default) and on the look-ahead grid, which keeps every execution's estimate.
# Usage: tests/bench/monitor_memory.sh REPMON_EXE [WORK_DIR [EXECUTIONS...]]
set -euo pipefail
exe="$1"
work="${2:-$(mktemp -d)}"
shift 2 || shift $#
counts=("$@")
if ((${#counts[@]} == 0)); then counts=(10000 100000 1000000); fi
mkdir -p "$work"
printf '%-12s %-14s %10s %12s\n' executions grid seconds peak_MB
for n in "${counts[@]}"; do
  log="$work/log_$n"
  if [[ ! -d "$log" ]]; then
    /usr/bin/python3 - "$log" "$n" <<'PY'
import os, sys
import numpy as np
folder, n = sys.argv[1], int(sys.argv[2])
os.makedirs(folder)
rng = np.random.default_rng(11)
np.save(f"{folder}/execution.npy", np.repeat(np.arange(n, dtype=np.int64), 20))
np.save(f"{folder}/value.npy", rng.normal(size=20 * n))
PY
  fi
  for policy in commissioning look-ahead; do
    line=$(/usr/bin/time -f '%e %M' "$exe" monitor --input "$log" --value-column value \
      --group-column execution --nominal 20 --threshold 0.5 --grid-policy "$policy" \
      --output "$work/out.csv" 2>&1 >/dev/null | tail -1)
    read -r seconds kilobytes <<< "$line"
    printf '%-12s %-14s %10s %12d\n' "$n" "$policy" "$seconds" $((kilobytes / 1024))
  done
done
