#!/usr/bin/python3
"""Times repmon's 2-D density estimates against scipy's gaussian_kde on the same pairs.

20,000 (torque, speed)-like pairs on a 256 x 256 grid, like for like: the same data, the same
diagonal kernel and the same grid. scipy's kernel covariance is the data's covariance times
Scott's factor squared; the pairs are made exactly uncorrelated (the speed's sample correlation
with the torque removed), so that this covariance is diagonal and equal to repmon's Scott
bandwidths squared. Both exact estimates are direct sums; scipy's is renormalised on the grid as
repmon's is, and the largest difference of the two is reported against the peak.

Usage: PYTHONPATH=BUILD/python tests/bench/kde2d_vs_scipy.py
"""
import timeit

import numpy as np
from scipy.stats import gaussian_kde

import repmon

N = 20000
GRID = 256


def pairs():
    rng = np.random.default_rng(2)
    speed = rng.uniform(-100.0, 100.0, N)
    torque = np.tanh(speed / 10.0) + 0.002 * speed + 0.1 * rng.standard_normal(N)
    speed -= np.cov(torque, speed)[0, 1] / np.var(torque, ddof=1) * (torque - torque.mean())
    return torque, speed


def best_of(run, repeats):
    run()
    return min(timeit.repeat(run, number=1, repeat=repeats))


def main():
    x, y = pairs()
    estimate = repmon.density2d(x, y, grid_size=GRID)
    hx, hy = estimate.bandwidth
    kde = gaussian_kde(np.vstack([x, y]), bw_method="scott")
    assert abs(kde.covariance[0, 1]) < 1e-12 * np.sqrt(kde.covariance[0, 0] * kde.covariance[1, 1])
    print(f"bandwidths: repmon ({hx:.6g}, {hy:.6g}), scipy "
          f"({np.sqrt(kde.covariance[0, 0]):.6g}, {np.sqrt(kde.covariance[1, 1]):.6g})")
    gx, gy = estimate.x, estimate.y
    mesh = np.vstack([np.repeat(gx, GRID), np.tile(gy, GRID)])

    def scipy_run():
        return kde(mesh).reshape(GRID, GRID)

    exact = repmon.density2d(x, y, (gx, gy), bandwidth=(hx, hy), method="exact").density
    reference = scipy_run()
    dx, dy = gx[1] - gx[0], gy[1] - gy[0]
    wx = np.full(GRID, dx); wx[[0, -1]] *= 0.5
    wy = np.full(GRID, dy); wy[[0, -1]] *= 0.5
    reference /= wx @ reference @ wy
    print(f"exact: largest difference from scipy {np.abs(exact - reference).max() / reference.max():.2e}"
          " of the peak")
    binned = repmon.density2d(x, y, (gx, gy), bandwidth=(hx, hy)).density
    print(f"binned: largest difference from exact {np.abs(binned - exact).max() / exact.max():.2e}"
          " of the peak")

    scipy_s = best_of(scipy_run, 3)
    exact_s = best_of(lambda: repmon.density2d(x, y, (gx, gy), bandwidth=(hx, hy), method="exact"), 3)
    binned_s = best_of(lambda: repmon.density2d(x, y, (gx, gy), bandwidth=(hx, hy)), 20)
    print(f"scipy gaussian_kde evaluate: {scipy_s * 1e3:.1f} ms")
    print(f"repmon exact:  {exact_s * 1e3:.1f} ms ({scipy_s / exact_s:.1f}x faster)")
    print(f"repmon binned: {binned_s * 1e3:.2f} ms ({scipy_s / binned_s:.0f}x faster)")


if __name__ == "__main__":
    main()
