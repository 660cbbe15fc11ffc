#!/usr/bin/env bash
# CTest: a study's quick variant with its figure, and its report generator
# (scripts/<study>_report.py, dashes as underscores) on it; the report must hold every heading given.
# Usage: study_report.sh REPMON WORK_DIR STUDY HEADING...
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
repmon=$1 work=$2 study=$3
shift 3
rm -rf "$work"
mkdir -p "$work"
"$repmon" run "$root/configs/quick/$study.json" --out "$work/$study" --threads 2 2>/dev/null
/usr/bin/python3 "$root/scripts/${study//-/_}_report.py" "$work/$study" "$work/report.md"
for heading in "$@"; do
  grep -qF "$heading" "$work/report.md" || { echo "report lacks '$heading'" >&2; exit 1; }
done
test -s "$work/figures/report/$study.png"
echo "$study report: $(wc -l < "$work/report.md") lines"
