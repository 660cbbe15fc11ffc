#!/usr/bin/env bash
# CTest: the quick configs' outputs are byte-identical to those recorded in
# shipped_outputs.sha256 (written by shipped_outputs.sh when the fixed-step RK4 integrator became
# the default; before, from the build before the experiments/ redesign). A change that moves results on purpose records the new checksums with
# `tests/golden/shipped_outputs.sh build/experiments/repmon /tmp/out > tests/golden/shipped_outputs.sha256`
# and says so in docs/reproduction.md.
# Usage: check_quick_outputs.sh REPMON WORK_DIR
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
"$here/shipped_outputs.sh" "$1" "$2" --quick-only > "$2.sha256"
if diff <(grep '^[0-9a-f]*  \./quick-' "$here/shipped_outputs.sha256") "$2.sha256"; then
  echo "golden: $(wc -l < "$2.sha256") result files of the quick configs are byte-identical"
else
  echo "golden: the quick configs' results differ from tests/golden/shipped_outputs.sha256" >&2
  exit 1
fi
