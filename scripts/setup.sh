#!/usr/bin/env bash
# Installs the Debian packages repmon needs, only when they are missing.
# Idempotent: a second run installs nothing and does not touch the network.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  ccache                   # compiler cache: the CI builds share unchanged objects
  libeigen3-dev            # linear algebra (monitor, sim)
  libsundials-dev          # CVODE integrator (sim)
  libceres-dev             # nonlinear least squares: sech-tanh fit (monitor)
  nlohmann-json3-dev       # strict JSON configs (experiments)
  libcli11-dev             # command-line parser of the repmon program
  zlib1g-dev libzstd-dev   # gzip and zstd logs read as they are (experiments/compressed_input)
  libhdf5-dev libmatio-dev # HDF5 tables and MATLAB files (experiments/table_input; optional)
  libisal-dev              # gzip logs inflated at about twice zlib's speed (optional)
  python3-h5py             # HDF5 seeds of the fuzzers (scripts/fuzz.sh)
  libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
  python3-matplotlib python3-numpy python3-scipy  # figures (scripts/, /usr/bin/python3)
  python3-statsmodels      # reference KDE timed by tests/bench/kde_vs_statsmodels.py
  pybind11-dev python3-dev # the Python module (python/), built for /usr/bin/python3
  python3-pytest           # its tests
  python3-pandas           # the frame functions (repmon.monitor_frame), optional at import
  python3-venv python3-pip python3-setuptools python3-wheel python3-build
                           # pip install / the wheel, offline (scripts/python_package_check.sh)
)
if [[ "${REPMON_WITH_MPI:-0}" == "1" ]]; then
  packages+=(libopenmpi-dev openmpi-bin)
fi
if [[ "${REPMON_WITH_CLANG:-0}" == "1" ]]; then
  # The sanitizer and fuzz build (scripts/sanitize_build.sh): clang compiles it about 3x faster
  # than g++ with the sanitizers, and only clang has libFuzzer.
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup.sh: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
# Refresh the package lists only when they are absent or a first install attempt fails.
if ! compgen -G "/var/lib/apt/lists/*_Packages" >/dev/null; then
  "${sudo_cmd[@]}" apt-get update -qq
fi
if ! "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup.sh: done" >&2
