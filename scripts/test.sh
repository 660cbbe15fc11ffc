#!/usr/bin/env bash
# Configures, builds and runs every test with CTest. Usage: scripts/test.sh [--sanitize]
#   --sanitize   build in build-sanitize/ with AddressSanitizer + UndefinedBehaviorSanitizer
# Warnings are errors. Set REPMON_WITH_MPI=1 to build and test the MPI sweep runner as well.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"

build_dir="$root/build"
extra=()
if [[ "${1:-}" == "--sanitize" ]]; then
  build_dir="$root/build-sanitize"
  extra+=(-DREPMON_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREPMON_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
if [[ "${REPMON_WITH_MPI:-0}" == "1" ]]; then extra+=(-DREPMON_WITH_MPI=ON); fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$root" -B "$build_dir" -DREPMON_WARNINGS_AS_ERRORS=ON "${extra[@]}" >/dev/null
cmake --build "$build_dir" -j"$jobs"
cd "$build_dir"
ctest --output-on-failure -j"$jobs"
