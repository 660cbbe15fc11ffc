#!/usr/bin/env bash
# CTest: the quick alarms study commissioned past the warm-up under each threshold design, and
# scripts/alarms_designs_report.py on the three; the report must hold every heading given.
# Usage: alarms_designs_report.sh REPMON WORK_DIR HEADING...
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
repmon=$1 work=$2
shift 2
rm -rf "$work"
mkdir -p "$work"
designs=()
for design in gamma resampled guaranteed; do
  "$repmon" run "$root/configs/quick/alarms-settled-$design.json" --out "$work/$design" \
    --threads 2 --no-figures --quiet
  designs+=("$design=$work/$design")
done
/usr/bin/python3 "$root/scripts/alarms_designs_report.py" "$work/report.md" "${designs[@]}"
for heading in "$@"; do
  grep -qF "$heading" "$work/report.md" || { echo "report lacks '$heading'" >&2; exit 1; }
done
test -s "$work/figures/report/designs.png"
echo "alarms designs report: $(wc -l < "$work/report.md") lines"
