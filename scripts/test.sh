#!/usr/bin/env bash
# Configures, builds and runs every test with CTest. Usage: scripts/test.sh [--sanitize | --mpi]
#   --sanitize   build in build-sanitize/ with clang, AddressSanitizer + UndefinedBehaviorSanitizer
#                (scripts/sanitize_build.sh; scripts/fuzz.sh builds its targets alike in build-fuzz/)
#   --mpi        build in build-mpi/ with the MPI sweep runner (OpenMPI) and run its tests,
#                which start `mpirun -np 2`
# Warnings are errors.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode="${1:-}"
if [[ -n "$mode" && "$mode" != "--sanitize" && "$mode" != "--mpi" ]]; then
  echo "usage: scripts/test.sh [--sanitize | --mpi]" >&2
  exit 2
fi
if [[ "$mode" == "--mpi" ]]; then export REPMON_WITH_MPI=1; fi
"$root/scripts/setup.sh"

jobs=$(nproc 2>/dev/null || echo 2)
build_dir="$root/build"
extra=()
targets=()
filter=()
case "$mode" in
  --sanitize)
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    ;;
  --mpi)
    # Only what MPI changes: the program and its MPI tests (the rest is the default build's).
    build_dir="$root/build-mpi"
    extra+=(-DREPMON_WITH_MPI=ON -DCMAKE_BUILD_TYPE=Release -DREPMON_BUILD_BENCHMARKS=OFF)
    targets+=(--target repmon mpi_tests)
    filter+=(-R '^MpiSweep\.')
    ;;
esac

source "$root/scripts/ccache_env.sh"
if [[ "$mode" == "--sanitize" ]]; then
  source "$root/scripts/sanitize_build.sh"
  build_dir="$sanitize_dir"
else
  cmake -S "$root" -B "$build_dir" -DREPMON_WARNINGS_AS_ERRORS=ON "${launcher[@]}" "${extra[@]}" \
    >/dev/null
fi
cmake --build "$build_dir" -j"$jobs" "${targets[@]}"
cd "$build_dir"
ctest --output-on-failure -j"$jobs" "${filter[@]}"
