"""Distances between samples against scipy.stats, an independent implementation, on fixed data
with ties and unequal sizes."""
import numpy as np
import pytest
from scipy import stats

import repmon


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sample_distances_equal_scipys(seed):
    rng = np.random.default_rng(seed)
    a = rng.standard_normal(700)
    b = 0.3 + 1.4 * rng.standard_normal(450)
    b[:50] = np.round(b[:50], 1)  # ties within b, and with a after rounding a too
    a[:30] = np.round(a[:30], 1)
    d = repmon.sample_distances(a, b)
    assert d["wasserstein"] == pytest.approx(stats.wasserstein_distance(a, b), rel=1e-12)
    assert d["ks"] == pytest.approx(stats.ks_2samp(a, b).statistic, rel=1e-12)
    assert d["energy"] == pytest.approx(stats.energy_distance(a, b), rel=1e-12)


def test_bad_samples_are_refused():
    with pytest.raises(ValueError, match="empty sample"):
        repmon.sample_distances(np.array([]), np.ones(3))
    with pytest.raises(ValueError, match="finite"):
        repmon.sample_distances(np.array([1.0, np.nan]), np.ones(3))
