#pragma once
// Distances between two samples themselves, without a density estimate: of their empirical
// distribution functions F_a and F_b, the Wasserstein-1 distance (the integral of |F_a - F_b|),
// the Kolmogorov-Smirnov statistic (the largest |F_a - F_b|) and the energy distance (Székely and
// Rizzo: sqrt(2 E|X - Y| - E|X - X'| - E|Y - Y'|), which equals sqrt(2 times the integral of
// (F_a - F_b)^2)). They are what scipy.stats computes as wasserstein_distance,
// ks_2samp(a, b).statistic and energy_distance. No bandwidth, no grid: the baselines a density
// distance is measured against.

#include <Eigen/Core>

namespace repmon::monitor {

/// The three distances of two samples, from one pass over both sorted samples.
struct SampleDistances {
  double wasserstein = 0.0;         ///< in the samples' units
  double kolmogorov_smirnov = 0.0;  ///< in [0, 1]
  double energy = 0.0;              ///< in the square root of the samples' units
};

/// A sample sorted ascending, what the distances start from (sort each execution once when it is
/// compared with many). InputError for an empty or non-finite sample.
Eigen::VectorXd SortedSample(const Eigen::Ref<const Eigen::VectorXd>& samples);

/// The distances of two sorted samples (SortedSample; not checked again), in O(n + m).
SampleDistances DistancesOfSorted(const Eigen::Ref<const Eigen::VectorXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b);

/// The same for unsorted samples.
SampleDistances SampleDistancesOf(const Eigen::Ref<const Eigen::VectorXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b);

}  // namespace repmon::monitor
