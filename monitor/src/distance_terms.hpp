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
/// integrand is (roots(p) - roots(q))^2, which lets many pairs share each density's roots.
Eigen::VectorXd HellingerRoots(const Eigen::Ref<const Eigen::VectorXd>& p);
/// The distance from the integrand's integral; `identical`: p and q are the same values.
double OverlapDistance(Metric metric, double integral, bool identical);

}  // namespace repmon::monitor::detail
