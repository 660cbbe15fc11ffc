#!/usr/bin/env bash
# Times a real sweep (configs/sweeps/scaling.json, 200 cases) on 1 and 2 threads and on 1 and 2
# MPI ranks, checks that all four give the same cases.csv, and measures the peak memory of
# sweeps of 1,000 and 10,000 tiny cases. Prints Markdown tables for docs/performance.md.
# Usage: tests/bench/sweep_scaling.sh [WORK_DIR]     (about 7 minutes on 2 cores)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=${1:-$(mktemp -d /tmp/repmon_sweep_scaling.XXXXXX)}
mkdir -p "$work"
export REPMON_WITH_MPI=1
"$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j2 --target repmon >/dev/null
cmake -S "$root" -B "$root/build-mpi" -DCMAKE_BUILD_TYPE=Release -DREPMON_WITH_MPI=ON \
  -DREPMON_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$root/build-mpi" -j2 --target repmon >/dev/null
serial="$root/build/experiments/repmon"
parallel="$root/build-mpi/experiments/repmon"
config="$root/configs/sweeps/scaling.json"

seconds() { /usr/bin/python3 -c "import json,sys; print(f\"{json.load(open(sys.argv[1]))['seconds']:.1f}\")" "$1"; }

rm -rf "$work"/t1 "$work"/t2 "$work"/r1 "$work"/r2
"$serial" run "$config" --out "$work/t1" --threads 1 2>/dev/null || true
"$serial" run "$config" --out "$work/t2" --threads 2 2>/dev/null || true
mpirun -np 1 --oversubscribe --allow-run-as-root "$parallel" run "$config" --out "$work/r1" --threads 1 2>/dev/null || true
mpirun -np 2 --oversubscribe --allow-run-as-root "$parallel" run "$config" --out "$work/r2" --threads 1 2>/dev/null || true
for d in t2 r1 r2; do
  cmp -s "$work/t1/cases.csv" "$work/$d/cases.csv" || { echo "cases.csv of $d differs" >&2; exit 1; }
done
t1=$(seconds "$work/t1/timings.json"); t2=$(seconds "$work/t2/timings.json")
r1=$(seconds "$work/r1/timings.json"); r2=$(seconds "$work/r2/timings.json")
cases=$(($(wc -l <"$work/t1/cases.csv") - 1))
echo "| $cases-case sweep (scaling.json) | wall time (s) | speedup |"
echo "|---|---|---|"
echo "| 1 thread | $t1 | 1.00 |"
echo "| 2 threads | $t2 | $(/usr/bin/python3 -c "print(f'{$t1/$t2:.2f}')") |"
echo "| 1 MPI rank (1 thread) | $r1 | 1.00 |"
echo "| 2 MPI ranks (1 thread each) | $r2 | $(/usr/bin/python3 -c "print(f'{$r1/$r2:.2f}')") |"
echo "(all four cases.csv identical)"

# Peak memory: tiny cases (a 0.4 s task, 2 runs per class), no per-case folders, no figures
# (the plotting script would otherwise be the largest process measured).
cat >"$work/tiny.json" <<'TASK'
{"name": "tiny", "start": [0.2, -0.3], "initial_dwell": 0.05,
 "moves": [{"target": [0.5, -0.6], "dwell": 0.1}, {"target": [0.2, -0.3], "dwell": 0.05}]}
TASK
echo
echo "| cases | wall time (s) | peak RSS (MiB) |"
echo "|---|---|---|"
for n in 1000 10000; do
  cat >"$work/memory-$n.json" <<JSON
{"study": "pd-temperature", "task": "tiny.json", "runs_per_class": 2, "delta_t": [25],
 "sweep": {"parameters": [{"path": "/fault_wear", "range": {"start": 5, "stop": 50, "count": $n}}],
           "keep_case_outputs": false}}
JSON
  rm -rf "$work/m$n"
  /usr/bin/time -v "$serial" run "$work/memory-$n.json" --out "$work/m$n" --threads 2 --no-figures \
    2>"$work/m$n.log" || true
  rss=$(awk '/Maximum resident set size/ {print $6}' "$work/m$n.log")
  echo "| $n | $(seconds "$work/m$n/timings.json") | $((rss / 1024)) |"
done
