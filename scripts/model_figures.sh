#!/usr/bin/env bash
# The plant's figures in docs/figures/: friction curves (the paper's Fig. 1a and 1b) and the
# motor torque of each shipped task. Usage: scripts/model_figures.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$("$root/scripts/build.sh")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/experiments/repmon" friction --output "$work/friction.csv"
"$build/experiments/repmon" simulate "$root/configs/simulate-tasks.json" --out "$work/tasks" 2>/dev/null
mkdir -p "$root/docs/figures"
/usr/bin/python3 "$root/scripts/plot_model.py" "$work/friction.csv" "$work/tasks/executions.csv" \
  "$root/docs/figures"
