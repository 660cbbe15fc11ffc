#!/usr/bin/python3
"""Times `repmon.density` from Python against statsmodels' FFT KDE with the same bandwidth, the
binding's per-call overhead, and `repmon.monitor` with and without a threshold design.

Like for like: the same 20,000 samples (as kde_vs_statsmodels.py), 1,024 grid points, and one
fixed bandwidth, repmon's normal rule, handed to both (statsmodels' own rule would add its
sorting). The grids differ in reach: statsmodels cuts at 3 bandwidths beyond the data, repmon at
4. The overhead is a call that does almost nothing (`sech_tanh_weights` on one speed) and the
Python call of the estimate against bench_monitor's BM_DensityBinned (C++, same data). The monitor
calls are on bench_threshold_design's commissioning: 60 executions of 2,000 gamma(6, 0.5) values,
given as one array with an integer `groups` array, kappa = 1, ARL0 = 1,000.

Usage: PYTHONPATH=BUILD_DIR/python tests/bench/python_binding_bench.py BUILD_DIR
"""
import json
import subprocess
import sys
import timeit

import numpy as np
from statsmodels.nonparametric.kde import KDEUnivariate

import repmon

N = 20000
GRID = 1024
MONITOR_EXECUTIONS = 60
MONITOR_SAMPLES = 2000


def best(function, number):
    function()
    return min(timeit.repeat(function, number=number, repeat=5)) / number


def cpp_binned_seconds(build_dir):
    out = subprocess.run(
        [f"{build_dir}/tests/bench/bench_monitor", "--benchmark_format=json",
         "--benchmark_filter=BM_DensityBinned$", "--benchmark_min_time=0.5"],
        check=True, capture_output=True, text=True).stdout
    b = json.loads(out)["benchmarks"][0]
    return b["real_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]


def monitor_seconds():
    """Best of 3 for monitor without a design and with the resampled one; one guaranteed call."""
    rng = np.random.default_rng(1)
    values = rng.gamma(6.0, 0.5, size=MONITOR_EXECUTIONS * MONITOR_SAMPLES)
    groups = np.repeat(np.arange(MONITOR_EXECUTIONS), MONITOR_SAMPLES)

    def call(**design):
        return lambda: repmon.monitor(values, groups, nominal=MONITOR_EXECUTIONS, kappa=1.0, **design)

    bare = min(timeit.repeat(call(), number=1, repeat=3))
    designed = min(timeit.repeat(call(arl=1000), number=1, repeat=3))
    guaranteed = timeit.timeit(call(arl=1000, arl_guarantee=0.9), number=1)
    return bare, designed, guaranteed


def main():
    build_dir = sys.argv[1] if len(sys.argv) > 1 else "build"
    rng = np.random.default_rng(1)
    x = rng.standard_normal(N) + np.where(np.arange(N) % 3 == 0, 3.0, 0.0)
    bandwidth = repmon.density(x, grid_size=GRID).bandwidth
    kde = KDEUnivariate(x)
    sm = best(lambda: kde.fit(kernel="gau", bw=bandwidth, fft=True, gridsize=GRID), 200)
    py = best(lambda: repmon.density(x, bandwidth=bandwidth, grid_size=GRID), 200)
    py_rule = best(lambda: repmon.density(x, grid_size=GRID), 200)
    one = np.zeros(1)
    call = best(lambda: repmon.sech_tanh_weights(one, 0.0145, 0.0455), 100000)
    cpp = cpp_binned_seconds(build_dir)
    print(f"bandwidth (repmon's normal rule, given to both): {bandwidth:.6g}")
    print(f"statsmodels KDEUnivariate.fit(fft=True, bw=h): {sm * 1e6:9.1f} us")
    print(f"repmon.density(x, bandwidth=h):               {py * 1e6:9.1f} us")
    print(f"repmon.density(x) (its own rule):              {py_rule * 1e6:9.1f} us")
    print(f"speed-up over statsmodels, same bandwidth:     {sm / py:9.1f} x")
    print(f"C++ BM_DensityBinned (bench_monitor):          {cpp * 1e6:9.1f} us")
    print(f"Python call minus the C++ estimate on a given grid (binding, covering grid): "
          f"{(py_rule - cpp) * 1e6:.1f} us")
    print(f"a near-empty call (sech_tanh_weights, 1 value): {call * 1e9:8.0f} ns")
    bare, designed, guaranteed = monitor_seconds()
    print(f"repmon.monitor, 60 executions, no design:      {bare * 1e3:9.1f} ms")
    print(f"repmon.monitor, arl=1000 (resampled design):   {designed * 1e3:9.1f} ms")
    print(f"repmon.monitor, arl=1000, arl_guarantee=0.9:   {guaranteed:9.2f} s")


if __name__ == "__main__":
    main()
