#!/usr/bin/env bash
# Builds repmon with g++ and with clang (Release, build-gcc-compare/ and build-clang-compare/)
# and checks that both give byte-identical results for shipped configs: `repmon simulate
# configs/simulate-tasks.json` (executions.csv and .json) and `repmon run` on the quick wear-test.
# Not part of .ci/run (two more full builds); its last result is in docs/performance.md.
# Usage: tests/compare_compilers.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
REPMON_WITH_CLANG=1 "$root/scripts/setup.sh"  # installs clang
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="$root"
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for compiler in g++ clang++; do
  build="$root/build-${compiler%++}-compare"
  [[ "$compiler" == g++ ]] && build="$root/build-gcc-compare"
  CXX=$compiler cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DREPMON_BUILD_TESTS=OFF \
    -DREPMON_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
  cmake --build "$build" -j"$(nproc 2>/dev/null || echo 2)" --target repmon >/dev/null
  "$build/experiments/repmon" simulate "$root/configs/simulate-tasks.json" --out "$out/$compiler-simulate" \
    --threads 2 2>/dev/null
  "$build/experiments/repmon" run "$root/configs/quick/wear-test.json" --out "$out/$compiler-wear" \
    --threads 2 --no-figures 2>/dev/null
done
status=0
for file in simulate/executions.csv simulate/executions.json wear/summary.json wear/indicators.csv; do
  if cmp -s "$out/g++-$file" "$out/clang++-$file"; then
    echo "compare_compilers: $file identical ($(sha256sum < "$out/g++-$file" | cut -c1-16))"
  else
    echo "compare_compilers: $file DIFFERS between g++ and clang" >&2
    status=1
  fi
done
exit $status
