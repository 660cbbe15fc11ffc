#!/usr/bin/env bash
# CTest: the quick multivariate study with its figure, and scripts/multivariate_report.py on it;
# the report must hold both designs' tables, the isolation and the cost sections.
# Usage: multivariate_report.sh REPMON WORK_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
rm -rf "$2"
mkdir -p "$2"
"$1" run "$root/configs/quick/multivariate.json" --out "$2/multivariate" --threads 2 2>/dev/null
/usr/bin/python3 "$root/scripts/multivariate_report.py" "$2/multivariate" "$2/report.md"
for heading in "## Over the temperature spread" "## Over the fault size" \
    "## Does the (τ, φ̇) density match" "## Isolation" "## Cost"; do
  grep -qF "$heading" "$2/report.md" || { echo "report lacks '$heading'" >&2; exit 1; }
done
test -s "$2/figures/report/multivariate.png"
echo "multivariate report: $(wc -l < "$2/report.md") lines"
