#pragma once
// Internal to monitor/: the overlap metrics (all but Wasserstein-1 and Kolmogorov-Smirnov) as an
// integral of a pointwise function of the two densities, shared by the 1-D and 2-D distances,
// which differ only in how they integrate.

#include <Eigen/Core>

#include "repmon/monitor/distance.hpp"

namespace repmon::monitor::detail {

/// False for Wasserstein-1 and Kolmogorov-Smirnov, which need a CDF (1-D only).
bool IsOverlapMetric(Metric metric);
/// The metric's integrand at each point (negative round-off clamped to zero first).
Eigen::VectorXd OverlapIntegrand(Metric metric, const Eigen::Ref<const Eigen::VectorXd>& p,
                                 const Eigen::Ref<const Eigen::VectorXd>& q);
/// sqrt of each density value (negative round-off clamped to zero first): the Hellinger
/// integrand is HellingerIntegrand(roots(p), roots(q)), which lets many pairs share each
/// density's roots.
Eigen::VectorXd HellingerRoots(const Eigen::Ref<const Eigen::VectorXd>& p);
/// (root_p - root_q)^2 at each point.
Eigen::VectorXd HellingerIntegrand(const Eigen::Ref<const Eigen::VectorXd>& root_p,
                                   const Eigen::Ref<const Eigen::VectorXd>& root_q);
/// Throws InputError unless the two estimates share their grid.
void CheckSameGrid(const DensityEstimate& p, const DensityEstimate& q);
/// The distance from the integrand's integral; `identical`: p and q are the same values.
double OverlapDistance(Metric metric, double integral, bool identical);

}  // namespace repmon::monitor::detail
