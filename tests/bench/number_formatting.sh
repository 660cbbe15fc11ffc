#!/usr/bin/env bash
# Whole commands with the numbers formatted by WriteShortestDouble (the default build) against a
# build that formats them with std::to_chars (REPMON_FORMAT_WITH_TO_CHARS, built here in
# build-tochars/ through ccache: only shortest_double.cpp differs). Runs each command RUNS times
# (default 5) alternating the two programs, checks that both wrote the same bytes, and prints
# the median wall times and their ratio.
# Usage: tests/bench/number_formatting.sh DEFAULT_REPMON [RUNS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
default_exe="$1"
runs="${2:-5}"
source "$root/scripts/ccache_env.sh"
cmake -S "$root" -B "$root/build-tochars" -DREPMON_FORMAT_WITH_TO_CHARS=ON -DREPMON_BUILD_TESTS=OFF \
  -DREPMON_BUILD_BENCHMARKS=OFF -DREPMON_BUILD_PYTHON=OFF "${launcher[@]}" > /dev/null
cmake --build "$root/build-tochars" -j"$(nproc)" --target repmon > /dev/null
tochars_exe="$root/build-tochars/experiments/repmon"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The commands: simulate's CSV of 240 executions of the three tasks (about 2.6 M rows), and a
# monitor of that log.
sed 's/"executions": 3/"executions": 240/' "$root/configs/simulate-tasks.json" > "$work/sim.json"
sed -i "s|\"tasks/|\"$root/configs/tasks/|g" "$work/sim.json"
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR + 1) / 2)]}'; }
time_one() {  # exe name command...: the wall seconds, the output left in $work/$name
  local exe=$1 name=$2
  shift 2
  rm -rf "$work/$name"
  /usr/bin/time -f "%e" "$exe" "$@" 2>&1 >/dev/null | tail -1
}
for command in simulate monitor; do
  : > "$work/own.times"
  : > "$work/tochars.times"
  for ((run = 0; run < runs; ++run)); do
    for variant in own tochars; do
      exe=$default_exe
      [[ $variant == tochars ]] && exe=$tochars_exe
      if [[ $command == simulate ]]; then
        time_one "$exe" "sim_$variant" simulate "$work/sim.json" --out "$work/sim_$variant" --threads 2 >> "$work/$variant.times"
      else
        time_one "$exe" "mon_$variant.csv" monitor --input "$work/sim_own/executions.csv" --value-column tau1 \
          --group-column execution --task-column task --speed-column dphi1 --nominal 5 --threshold 1 \
          --output "$work/mon_$variant.csv" >> "$work/$variant.times"
      fi
    done
  done
  if [[ $command == simulate ]]; then
    cmp "$work/sim_own/executions.csv" "$work/sim_tochars/executions.csv"
  else
    cmp "$work/mon_own.csv" "$work/mon_tochars.csv"
  fi
  own=$(median < "$work/own.times")
  tochars=$(median < "$work/tochars.times")
  awk -v c="$command" -v a="$own" -v b="$tochars" \
    'BEGIN {printf "%-9s WriteShortestDouble %.2f s, std::to_chars %.2f s: to_chars / own = %.3f\n", c, a, b, b / a}'
done
