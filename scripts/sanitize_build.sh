# Sourced by scripts/test.sh --sanitize and scripts/fuzz.sh: clang with AddressSanitizer and
# UndefinedBehaviorSanitizer on every object (clang compiles them with the sanitizers about 3x
# faster than g++). The sanitizer tests build in build-sanitize/ without libFuzzer's coverage,
# which made the Monte Carlo design tests 2-3x slower (docs/performance.md); the fuzz targets build
# in build-fuzz/ with it (`sanitize_fuzzers=1` before sourcing). With a warm ccache the second
# build is cache hits.
# Expects `root` to be the checkout and `launcher` from ccache_env.sh; sets `sanitize_dir` and
# configures it.
export REPMON_WITH_CLANG=1
"$root/scripts/setup.sh"
if [[ "${sanitize_fuzzers:-0}" == 1 ]]; then
  sanitize_dir="$root/build-fuzz"
  fuzzers=ON
else
  sanitize_dir="$root/build-sanitize"
  fuzzers=OFF
fi
# Line tables are all the sanitizers' reports need (file:line in every frame); with full debug
# information the library sources took about a third longer to compile (docs/performance.md).
CXX=clang++ CC=clang cmake -S "$root" -B "$sanitize_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DREPMON_SANITIZE=ON \
  -DREPMON_BUILD_FUZZERS="$fuzzers" -DREPMON_BUILD_BENCHMARKS=OFF -DREPMON_WARNINGS_AS_ERRORS=ON \
  "${launcher[@]}" >/dev/null
