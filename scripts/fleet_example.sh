#!/usr/bin/env bash
# The worked fleet example of docs/monitoring.md, end to end: four robots simulated with
# `repmon simulate` (three wear out, each from its own execution on and at its own temperature;
# one stays healthy), their logs merged into one with a robot column, monitored with one stream
# per robot, scored against the simulated wear, and drawn.
# Usage: scripts/fleet_example.sh REPMON_EXE OUT_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe="$1"
out="$2"
mkdir -p "$out"
# robot: the execution index of the wear's midpoint (Eq. 9; "none": no wear) and the temperature
robots=("r1 25 28" "r2 40 33" "r3 none 30" "r4 55 36")
for spec in "${robots[@]}"; do
  read -r name midpoint temperature <<< "$spec"
  if [[ "$midpoint" == none ]]; then
    wear='{"mode": "fixed", "value": 0}'
  else
    wear="{\"mode\": \"profile\", \"w0\": 0, \"wf\": 50, \"jm\": $midpoint, \"b\": 2}"
  fi
  cat > "$out/$name.json" <<EOF
{"tasks": ["$root/configs/tasks/pick-and-place.json"], "executions": 70,
 "seed": $((1000 + ${#name} + ${name#r})), "output_rate": 200,
 "temperature": {"mode": "fixed", "value": $temperature}, "wear": $wear}
EOF
  rm -rf "$out/$name"
  "$exe" simulate "$out/$name.json" --out "$out/$name" --columns execution,wear,tau1,dphi1 \
    --threads 2 2> /dev/null
done
# One log, the robots' rows interleaved execution by execution, as a plant's historian gives them.
/usr/bin/python3 - "$out" "${robots[@]}" <<'PY'
import csv, sys
out, names = sys.argv[1], [spec.split()[0] for spec in sys.argv[2:]]
tables = {}
for name in names:
    with open(f"{out}/{name}/executions.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    by_execution = {}
    for row in body:
        by_execution.setdefault(row[0], []).append(row)
    tables[name] = by_execution
with open(f"{out}/fleet.csv", "w", newline="") as f:
    writer = csv.writer(f, lineterminator="\n")
    writer.writerow(["robot"] + header)
    for execution in tables[names[0]]:
        for name in names:
            for row in tables[name].get(execution, []):
                writer.writerow([name] + row)
PY
"$exe" monitor --input "$out/fleet.csv" --stream-column robot --value-column tau1 \
  --group-column execution --speed-column dphi1 --weighting sech-tanh --nominal 15 \
  --arl 500 --reset-after-alarm --keep wear --threads 2 --output "$out/monitor.csv" \
  --summary "$out/monitor.json"
"$exe" score --input "$out/monitor.csv" --stream-column robot --fault-if 'wear>=5' --within 10 \
  --output "$out/score.csv" --executions "$out/scored.csv" --summary "$out/score.json"
/usr/bin/python3 "$root/scripts/plot_score.py" "$out/score.png" "$out/scored.csv"
cat "$out/score.csv"
