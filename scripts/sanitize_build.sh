# Sourced by scripts/test.sh --sanitize and scripts/fuzz.sh, which share one build: clang with
# AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage on every object, in
# build-sanitize/. It serves the sanitizer tests and the fuzz targets, so the CI compiles the
# sources once for both (and clang compiles them with the sanitizers about 3x faster than g++).
# Expects `root` to be the checkout and `launcher` from ccache_env.sh; sets `sanitize_dir` and
# configures it.
export REPMON_WITH_CLANG=1
"$root/scripts/setup.sh"
sanitize_dir="$root/build-sanitize"
# Line tables are all the sanitizers' reports need (file:line in every frame); with full debug
# information the library sources took about a third longer to compile (docs/performance.md).
CXX=clang++ CC=clang cmake -S "$root" -B "$sanitize_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DREPMON_SANITIZE=ON \
  -DREPMON_BUILD_FUZZERS=ON -DREPMON_BUILD_BENCHMARKS=OFF -DREPMON_WARNINGS_AS_ERRORS=ON \
  "${launcher[@]}" >/dev/null
