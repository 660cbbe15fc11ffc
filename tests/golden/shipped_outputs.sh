#!/usr/bin/env bash
# Runs every shipped config with the given repmon program and prints a checksum per result file
# (summary.json, the CSV tables, cases.csv, executions.csv/json), for comparing two builds byte
# for byte: `tests/golden/shipped_outputs.sh build/experiments/repmon /tmp/out > new.sha256`,
# then `diff tests/golden/shipped_outputs.sha256 new.sha256`. Timings (wall-clock) are left out.
# Usage: shipped_outputs.sh REPMON OUT_DIR [--quick-only]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
repmon=$(realpath "$1")
out=$2
quick_only=${3:-}
rm -rf "$out"
mkdir -p "$out"
configs=("$root"/configs/quick/*.json)
if [[ "$quick_only" != "--quick-only" ]]; then
  configs+=("$root"/configs/*.json "$root"/configs/sweeps/*.json)
fi
for config in "${configs[@]}"; do
  name=$(basename "$(dirname "$config")")-$(basename "$config" .json)
  if [[ "$(basename "$config")" == simulate-tasks.json ]]; then
    "$repmon" simulate "$config" --out "$out/$name" --threads 2 2>/dev/null
  else
    "$repmon" run "$config" --out "$out/$name" --threads 2 --no-figures 2>/dev/null
  fi
done
cd "$out"
find . -type f \( -name '*.csv' -o -name '*.json' \) ! -name 'timings.*' ! -name 'config.resolved.json' \
  | LC_ALL=C sort | xargs sha256sum
