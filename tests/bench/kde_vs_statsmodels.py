#!/usr/bin/python3
"""Times repmon's binned KDE against statsmodels' FFT KDE on the same data and grid.

Both estimate 20,000 samples on 1,024 grid points with the normal-reference bandwidth. repmon's
figure comes from the Google Benchmark program bench_monitor (BM_DensityBinned, and
BM_LinearBinningPass for one binning pass), run in the same invocation.

Usage: tests/bench/kde_vs_statsmodels.py BUILD_DIR
"""
import json
import subprocess
import sys
import timeit

import numpy as np
from statsmodels.nonparametric.kde import KDEUnivariate

N = 20000
GRID = 1024


def statsmodels_seconds():
    rng = np.random.default_rng(1)
    x = rng.standard_normal(N) + np.where(np.arange(N) % 3 == 0, 3.0, 0.0)
    kde = KDEUnivariate(x)

    def run():
        kde.fit(kernel="gau", bw="normal_reference", fft=True, gridsize=GRID)

    run()
    repeats = 200
    best = min(timeit.repeat(run, number=repeats, repeat=5)) / repeats
    return best


def repmon_seconds(build_dir):
    out = subprocess.run(
        [f"{build_dir}/tests/bench/bench_monitor", "--benchmark_format=json",
         "--benchmark_filter=BM_DensityBinned|BM_LinearBinningPass|BM_DensityExact",
         "--benchmark_min_time=0.5"],
        check=True, capture_output=True, text=True).stdout
    times = {}
    for b in json.loads(out)["benchmarks"]:
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
        times[b["name"]] = b["real_time"] * scale
    return times


def main():
    build_dir = sys.argv[1] if len(sys.argv) > 1 else "build"
    sm = statsmodels_seconds()
    rp = repmon_seconds(build_dir)
    binned = rp["BM_DensityBinned"]
    binning = rp["BM_LinearBinningPass"]
    print(f"statsmodels KDEUnivariate.fit(fft=True): {sm * 1e6:9.1f} us")
    print(f"repmon binned estimate:                  {binned * 1e6:9.1f} us")
    print(f"repmon exact estimate:                   {rp['BM_DensityExact'] * 1e6:9.1f} us")
    print(f"one linear-binning pass:                 {binning * 1e6:9.1f} us")
    print(f"speed-up over statsmodels:               {sm / binned:9.1f} x  (goal >= 20)")
    print(f"binned estimate / binning pass:          {binned / binning:9.2f}    (goal <= 2)")


if __name__ == "__main__":
    main()
