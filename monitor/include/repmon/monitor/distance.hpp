#pragma once
// Distances between two densities sampled on one shared grid (the paper's Eq. 4 and relatives).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "repmon/monitor/density.hpp"
#include "repmon/monitor/grid.hpp"

namespace repmon::monitor {

enum class Metric {
  kHellinger,        ///< sqrt(1/2 * int (sqrt p - sqrt q)^2), in [0, 1]: the paper's
  kKullbackLeibler,  ///< int p log(p/q), nats; q = 0 is read as the smallest normal double
  kJensenShannon,    ///< (KL(p||m) + KL(q||m))/2 with m = (p+q)/2, nats, in [0, ln 2]
  kTotalVariation,   ///< 1/2 int |p - q|, in [0, 1]
  kBhattacharyya,    ///< -log int sqrt(p q), in [0, inf)
  /// int |F_p - F_q| dx, the Wasserstein-1 (earth mover's) distance in the signal's units: it
  /// keeps growing with the shift where the overlap measures above saturate at no overlap.
  kWasserstein,
  kKolmogorovSmirnov,  ///< max |F_p - F_q|, the largest gap between the CDFs, in [0, 1]
};

/// hellinger, kl, js, tv, bhattacharyya, wasserstein, ks
Metric ParseMetric(std::string_view text);
std::string ToString(Metric metric);

/// Distance between densities `p` and `q` given at the points of `grid`. Negative round-off is
/// clamped to zero before any square root or logarithm. Distance(p, p) is exactly 0.
double Distance(const Grid& grid, const Eigen::Ref<const Eigen::VectorXd>& p,
                const Eigen::Ref<const Eigen::VectorXd>& q, Metric metric = Metric::kHellinger);

/// The same for two estimates, which must share their grid (checked), counting their overflow
/// cells (DensityOptions::overflow_cells) when they have them: a cell adds its term to an
/// overlap integral as a point mass would, and the CDFs of Wasserstein-1 and Kolmogorov-Smirnov
/// start at the mass below the grid (Wasserstein-1 then sees that mass beyond the grid's end, not
/// how far beyond).
double Distance(const DensityEstimate& p, const DensityEstimate& q,
                Metric metric = Metric::kHellinger);

/// Hellinger distance; the default metric, spelled out for readability.
inline double Hellinger(const DensityEstimate& p, const DensityEstimate& q) {
  return Distance(p, q, Metric::kHellinger);
}

}  // namespace repmon::monitor
