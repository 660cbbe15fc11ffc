#!/usr/bin/env bash
# The paper reproduction: set-up, build, the five studies on their configs, their figures, and
# docs/reproduction.md regenerated from the results; then the multivariate study, which goes
# beyond the paper, and docs/multivariate.md from it; then the benchmark of the paper's detector
# against others, and docs/benchmark.md; then the alarms study (run lengths, delays, isolation)
# and docs/alarms.md; then the same sequences commissioned past the warm-up under three threshold
# designs (gamma, resampled, guaranteed) and docs/alarms-designs.md; then the in-control study
# (whether the threshold designs keep their promised run length over many commissionings) and
# docs/in-control.md.
# Usage: scripts/reproduce.sh [--quick] [--threads N]
#   --quick   the quick variants (configs/quick/), a couple of minutes
# Results go to results/ (results-quick/ with --quick), one folder per study, replaced each run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
configs="$root/configs"
results="$root/results"
report="$root/docs/reproduction.md"
multivariate_report="$root/docs/multivariate.md"
benchmark_report="$root/docs/benchmark.md"
alarms_report="$root/docs/alarms.md"
designs_report="$root/docs/alarms-designs.md"
in_control_report="$root/docs/in-control.md"
threads=0
while (($#)); do
  case "$1" in
    --quick) configs="$root/configs/quick"; results="$root/results-quick"
             report="$root/docs/reproduction-quick.md"
             multivariate_report="$root/docs/multivariate-quick.md"
             benchmark_report="$root/docs/benchmark-quick.md"
             alarms_report="$root/docs/alarms-quick.md"
             designs_report="$root/docs/alarms-designs-quick.md"
             in_control_report="$root/docs/in-control-quick.md" ;;
    --threads) threads="$2"; shift ;;
    *) echo "reproduce.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
build=$("$root/scripts/build.sh")
mkdir -p "$results"
start=$(date +%s)
for study in wear-test mixed-tasks weights pd-temperature pd-wear; do
  rm -rf "$results/$study"
  "$build/experiments/repmon" run "$configs/$study.json" --out "$results/$study" --threads "$threads"
done
/usr/bin/python3 "$root/scripts/reproduction_report.py" "$results" "$report" "$(($(date +%s) - start))"
rm -rf "$results/multivariate"
"$build/experiments/repmon" run "$configs/multivariate.json" --out "$results/multivariate" \
  --threads "$threads"
/usr/bin/python3 "$root/scripts/multivariate_report.py" "$results/multivariate" "$multivariate_report"
rm -rf "$results/benchmark"
"$build/experiments/repmon" run "$configs/benchmark.json" --out "$results/benchmark" \
  --threads "$threads"
/usr/bin/python3 "$root/scripts/benchmark_report.py" "$results/benchmark" "$benchmark_report"
rm -rf "$results/alarms"
"$build/experiments/repmon" run "$configs/alarms.json" --out "$results/alarms" --threads "$threads"
/usr/bin/python3 "$root/scripts/alarms_report.py" "$results/alarms" "$alarms_report"
designs=()
for design in gamma resampled guaranteed; do
  rm -rf "$results/alarms-settled-$design"
  "$build/experiments/repmon" run "$configs/alarms-settled-$design.json" \
    --out "$results/alarms-settled-$design" --threads "$threads"
  designs+=("$design=$results/alarms-settled-$design")
done
/usr/bin/python3 "$root/scripts/alarms_designs_report.py" "$designs_report" "${designs[@]}"
rm -rf "$results/in-control"
"$build/experiments/repmon" run "$configs/in-control.json" --out "$results/in-control" \
  --threads "$threads"
/usr/bin/python3 "$root/scripts/in_control_report.py" "$results/in-control" "$in_control_report"
echo "reproduce.sh: results in $results, reports $report, $multivariate_report, $benchmark_report," \
  "$alarms_report, $designs_report, $in_control_report"
