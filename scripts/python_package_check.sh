#!/usr/bin/env bash
# The Python package as a user installs it, offline: `pip install --no-build-isolation .` into
# a fresh virtual environment, and the wheel of `python3 -m build --no-isolation --wheel` into
# another; each imports repmon, computes with it, and reports the program's version.
# Usage: scripts/python_package_check.sh PATH/TO/repmon   (run by CTest as python_package)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
exe="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/scripts/ccache_env.sh"
export CMAKE_ARGS="${launcher[*]:-}"
expected=$("$exe" --version | awk '{print $2}')

check() {  # $1: the environment's python
  local got
  got=$(cd "$work" && "$1" -c '
import numpy, repmon
assert repmon.cusum(numpy.array([1.0, 2.0, 3.0]), drift=0.5, threshold=2)["first_alarm"] == 2
print(repmon.__version__)')
  if [[ "$got" != "$expected" ]]; then
    echo "python_package_check: repmon.__version__ is '$got', repmon --version says '$expected'" >&2
    exit 1
  fi
}

/usr/bin/python3 -m venv --system-site-packages "$work/pip-env"
"$work/pip-env/bin/pip" install --no-build-isolation --no-index -q "$root"
check "$work/pip-env/bin/python"

(cd "$root" && /usr/bin/python3 -m build --no-isolation --wheel --outdir "$work/dist" >/dev/null)
/usr/bin/python3 -m venv --system-site-packages "$work/wheel-env"
"$work/wheel-env/bin/pip" install --no-index --no-deps -q "$work"/dist/repmon-*.whl
check "$work/wheel-env/bin/python"
echo "python_package_check: pip install and the wheel both give repmon $expected"
