#pragma once
// Rank statistics for judging whether an indicator follows a fault level monotonically (for
// example the distance to the reference against wear), whatever the shape of that relation.

#include <Eigen/Core>

namespace repmon::monitor {

/// Ranks 1 .. n of `values`; tied values share the average of the ranks they span.
/// Throws repmon::InputError on a NaN or infinity.
Eigen::VectorXd AverageRanks(const Eigen::Ref<const Eigen::VectorXd>& values);

/// Spearman's rank correlation: Pearson's correlation of the average ranks of x and y (so ties
/// are handled as in scipy.stats.spearmanr). NaN when x or y has no spread. Throws
/// repmon::InputError for different sizes, fewer than 2 values, or non-finite values.
double SpearmanCorrelation(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y);

}  // namespace repmon::monitor
