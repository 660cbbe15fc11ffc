#!/usr/bin/env bash
# Builds the libFuzzer targets in the fuzz build (build-fuzz/: clang, the sanitizers and
# libFuzzer's coverage, see scripts/sanitize_build.sh) and runs each for SECONDS (default 60),
# starting from seed corpora made of the shipped configs, task files and small CSV and journal
# files. A finding stops the script with exit 1 and leaves the crashing input in
# build-fuzz/findings/<target>/ (emptied at the start of each run, so the counts at the end
# are this run's); turn it into a regression test before fixing it.
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds="${1:-60}"
source "$root/scripts/ccache_env.sh"
sanitize_fuzzers=1
source "$root/scripts/sanitize_build.sh"
build="$sanitize_dir"
targets=(csv config task journal compressed npy hdf5 mat)
cmake --build "$build" -j"$(nproc 2>/dev/null || echo 2)" --target "${targets[@]/%/_fuzz}"

# Seed corpora (fresh each run; libFuzzer adds what it finds to them).
corpus="$build/corpus"
rm -rf "$corpus"
for target in "${targets[@]}"; do mkdir -p "$corpus/$target"; done
for folder in configs configs/quick configs/sweeps; do
  for file in "$root/$folder"/*.json; do cp "$file" "$corpus/config/${folder//\//-}-$(basename "$file")"; done
done
cp "$root"/configs/tasks/*.json "$corpus/task/"
# Inputs that once crashed a target (each fixed, with a test) stay in its corpus.
for target in "${targets[@]}"; do
  if [[ -d "$root/tests/fuzz/regressions/$target" ]]; then
    cp "$root/tests/fuzz/regressions/$target"/* "$corpus/$target/"
  fi
done
printf 'execution,tau1,dphi1\n0,0.5,10\n0,0.25,-3\n1,"1.5",2\n' > "$corpus/csv/long.csv"
printf '\xef\xbb\xbfa,"b,c"\n"x ""y""",2\n# comment\n\n3,4\n' > "$corpus/csv/quoted.csv"
head -c 4000 "$root/tests/golden/shipped_outputs.sha256" > "$corpus/csv/other.txt"
# Compressed logs: gzip by Python's module, zstd by the zstd tool when it is there.
/usr/bin/python3 - "$corpus" <<'PY'
import gzip, sys
for name in ("long.csv", "quoted.csv"):
    data = open(f"{sys.argv[1]}/csv/{name}", "rb").read()
    open(f"{sys.argv[1]}/compressed/{name}.gz", "wb").write(gzip.compress(data))
PY
# Columnar logs: npy columns, an HDF5 group and MAT v5 files, written by NumPy, h5py and SciPy
# where they are installed (each seed set may be empty; libFuzzer then starts from nothing).
/usr/bin/python3 - "$corpus" <<'PY' || echo "fuzz.sh: note: no numpy/h5py/scipy seeds" >&2
import sys
import numpy as np
out = sys.argv[1]
np.save(f"{out}/npy/f8.npy", np.linspace(0, 1, 7))
np.save(f"{out}/npy/i8.npy", np.arange(5, dtype="<i8"))
np.save(f"{out}/npy/u.npy", np.array(["pick", "stop-and-go"]))
np.save(f"{out}/npy/be.npy", np.arange(3, dtype=">i2"))
try:
    import h5py
    with h5py.File(f"{out}/hdf5/log.h5", "w") as f:
        f["execution"] = np.repeat(np.arange(3), 4)
        f["tau"] = np.linspace(-1, 1, 12)
        f["task"] = np.array([b"a", b"bb"] * 6)
except ImportError:
    pass
try:
    import scipy.io
    table = {"execution": np.repeat(np.arange(3), 4).astype(float), "tau": np.linspace(-1, 1, 12)}
    scipy.io.savemat(f"{out}/mat/struct.mat", {"log": table})
    scipy.io.savemat(f"{out}/mat/zipped.mat", {"log": table}, do_compression=True)
    scipy.io.savemat(f"{out}/mat/matrix.mat", {"m": np.arange(12.0).reshape(6, 2)})
except ImportError:
    pass
PY
if command -v zstd >/dev/null; then
  zstd -q -c "$corpus/csv/long.csv" > "$corpus/compressed/long.csv.zst"
fi
/usr/bin/python3 - "$corpus/journal" <<'PY'
import sys
def fnv(text):
    h = 0xcbf29ce484222325
    for b in text.encode():
        h ^= b
        h = (h * 0x100000001b3) % 2**64
    return format(h, '016x')
records = ['{"case":0,"seed":1,"status":"ok","message":"","figures":{"pd_raw":0.5},"seconds":0.1,"executions":4}',
           '{"case":1,"seed":2,"status":"failed","message":"CV_TOO_MUCH_WORK","figures":{},"seconds":0.2,"executions":1}']
text = ''.join(r + '\t' + fnv(r) + '\n' for r in records)
open(sys.argv[1] + '/good.journal', 'w').write(text)
open(sys.argv[1] + '/torn.journal', 'w').write(text + records[0][:20])
PY

# All at once, sharing the cores: each runs for SECONDS of wall time.
run_target() {
  local target=$1 findings="$build/findings/$1" extra=()
  rm -rf "$findings"
  mkdir -p "$findings"
  # The HDF5 and MAT readers run their library in a child process (isolated_read.hpp) whose
  # address space the program limits to kMaxIsolatedReadBytes (9 GiB) beyond what it inherits.
  # Under AddressSanitizer there is no such limit: its allocator is given a bound instead (a
  # larger allocation returns null, as it fails in the program), and libFuzzer's own
  # per-allocation limit is lifted for these two (it would save the child's refused allocation
  # as a finding; its RSS limit, 4096 MB, stays). The bound is 1 GiB, not the program's 9: no
  # input of at most 64 KiB (-max_len) holds data that needs more (zlib expands at most 1032
  # times, 66 MB), while AddressSanitizer takes seconds to poison a multi-GiB block that a corrupt
  # header asks for, which the hang detector (-timeout) reported as a finding on a busy machine.
  local environment=()
  if [[ "$target" == hdf5 || "$target" == mat ]]; then
    extra+=(-malloc_limit_mb=1048576)
    environment+=("ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=1024")
  fi
  if ! env "${environment[@]}" "$build/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" -max_len=65536 \
      -rss_limit_mb=4096 "${extra[@]}" -timeout=10 -artifact_prefix="$findings/" -print_final_stats=1 \
      "$corpus/$target" >"$build/${target}_fuzz.log" 2>&1; then
    echo "fuzz.sh: ${target}_fuzz found a crash; see $build/${target}_fuzz.log and $findings" >&2
    # The report's own lines, so that a CI log shows what was found without the build folder.
    grep -E -A12 '^==[0-9]+== ?ERROR|^SUMMARY' "$build/${target}_fuzz.log" | head -40 | sed "s/^/fuzz.sh: ${target}: /" >&2
    return 1
  fi
}
status=0
pids=()
for target in "${targets[@]}"; do
  echo "fuzz.sh: ${target}_fuzz for ${seconds} s"
  run_target "$target" & pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
# A failure inside libhdf5 or matio is contained by the child process (the program answers
# with an error line): the sanitizer's report is in the log, but it is the library's. One whose
# first frame outside the sanitizer and libc is repmon's own code is a finding.
library_failures() {  # log -> "ours library" counts of the sanitizer reports in it
  awk '
    /ERROR: AddressSanitizer|ERROR: UndefinedBehaviorSanitizer/ { open = 1; next }
    open && /^ *#[0-9]+ / {
      if ($0 ~ /__interceptor_|__asan|__sanitizer|__ubsan|__memcpy|__memmove|__memset|string\/|libc\.so/) next
      if ($0 ~ /libhdf5|libmatio|libz\.so|libsz/) library++; else ours++
      open = 0
    }
    END { print ours + 0, library + 0 }' "$1"
}
for target in hdf5 mat; do
  read -r ours library < <(library_failures "$build/${target}_fuzz.log")
  echo "fuzz.sh: ${target}_fuzz: $library failures inside the library (contained), $ours in repmon's code"
  if ((ours > 0)); then status=1; fi
done
for target in "${targets[@]}"; do
  runs=$(grep -E '^stat::number_of_executed_units' "$build/${target}_fuzz.log" | awk '{print $2}')
  echo "fuzz.sh: ${target}_fuzz: ${runs:-?} inputs run, $(ls "$build/findings/$target" | wc -l) findings"
done
exit $status
