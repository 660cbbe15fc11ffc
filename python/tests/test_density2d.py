"""2-D estimates from Python: the exact sum against scipy's gaussian_kde (an independent direct
sum), the binned one near it, and the distance between two estimates."""
import numpy as np
import pytest
from scipy.stats import gaussian_kde

import repmon


def uncorrelated_pairs(n, seed):
    rng = np.random.default_rng(seed)
    x = rng.standard_normal(n)
    y = 2.0 * rng.standard_normal(n) + 0.3 * x ** 2
    # Remove the sample correlation: scipy's kernel covariance is then diagonal, as repmon's is.
    y -= np.cov(x, y)[0, 1] / np.var(x, ddof=1) * (x - x.mean())
    return x, y


def trapezoid_2d(gx, gy, values):
    wx = np.full(gx.size, gx[1] - gx[0]); wx[[0, -1]] *= 0.5
    wy = np.full(gy.size, gy[1] - gy[0]); wy[[0, -1]] *= 0.5
    return wx @ values @ wy


def test_exact_equals_scipys_gaussian_kde():
    x, y = uncorrelated_pairs(800, 4)
    estimate = repmon.density2d(x, y, grid_size=64, method="exact")
    kde = gaussian_kde(np.vstack([x, y]), bw_method="scott")
    np.testing.assert_allclose(estimate.bandwidth, np.sqrt(np.diag(kde.covariance)), rtol=1e-12)
    mesh = np.vstack([np.repeat(estimate.x, 64), np.tile(estimate.y, 64)])
    reference = kde(mesh).reshape(64, 64)
    reference /= trapezoid_2d(estimate.x, estimate.y, reference)
    np.testing.assert_allclose(estimate.density, reference, rtol=0, atol=1e-12 * reference.max())


def test_weighted_exact_equals_a_numpy_direct_sum():
    x, y = uncorrelated_pairs(500, 9)
    w = np.random.default_rng(1).uniform(0.2, 3.0, x.size)
    # Scott's rule with weights as scipy applies it (its kernel covariance's diagonal).
    kde = gaussian_kde(np.vstack([x, y]), bw_method="scott", weights=w)
    hx, hy = np.sqrt(np.diag(kde.covariance))
    estimate = repmon.density2d(x, y, grid_size=48, method="exact", weights=w)
    np.testing.assert_allclose(estimate.bandwidth, (hx, hy), rtol=1e-12)
    kx = np.exp(-0.5 * ((estimate.x[None, :] - x[:, None]) / hx) ** 2)
    ky = np.exp(-0.5 * ((estimate.y[None, :] - y[:, None]) / hy) ** 2)
    reference = kx.T @ (w[:, None] * ky)
    reference /= trapezoid_2d(estimate.x, estimate.y, reference)
    np.testing.assert_allclose(estimate.density, reference, rtol=0, atol=1e-12 * reference.max())


def test_binned_is_close_to_exact_and_distances_work():
    x, y = uncorrelated_pairs(3000, 2)
    exact = repmon.density2d(x, y, grid_size=128, method="exact")
    binned = repmon.density2d(x, y, (exact.x, exact.y), bandwidth=exact.bandwidth)
    assert np.abs(binned.density - exact.density).max() < 1e-2 * exact.density.max()
    assert repmon.distance2d(exact, exact) == 0.0
    shifted = repmon.density2d(x + 0.5, y, (exact.x, exact.y), bandwidth=exact.bandwidth)
    assert 0.05 < repmon.distance2d(binned, shifted) < 1.0
    with pytest.raises(ValueError, match="CDF"):
        repmon.distance2d(binned, shifted, "wasserstein")
