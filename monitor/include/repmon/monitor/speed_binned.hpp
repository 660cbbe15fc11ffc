#pragma once
// Discriminant weights from labelled executions that need not be synchronised: in each speed bin
// the mean and variance of the signal over every sample of a class whose speed falls in the bin
// (the speed-binned form of Eqs. 14 and 19). Use it where executions differ in length or timing;
// synchronised runs of one task are better served by ClassStatistics and the worst-case envelope
// (discriminant.hpp), which keep apart what the binned form pools: samples at the same speed but
// in other phases of the task.

#include <Eigen/Core>

#include "repmon/monitor/discriminant.hpp"

namespace repmon::monitor {

/// How a bin's weight is formed from its class statistics.
enum class WeightCriterion {
  kFisher,          ///< (m1 - m0) / (s1 + s0), Eq. 19
  kMeanDifference,  ///< m1 - m0, Eq. 14 (before its scaling to unit length)
};

struct BinnedClassStatistics {
  Eigen::VectorXd bin_center;   ///< rad/s
  Eigen::VectorXi count[2];     ///< samples per class (0: fault-free, 1: faulty)
  Eigen::VectorXd mean[2];      ///< NaN where the class has no sample in the bin
  Eigen::VectorXd variance[2];  ///< divided by the count, as Eq. 15 does
  Eigen::VectorXd weight;       ///< NaN where either class has fewer than the minimum
};

/// `value`, `speed` and `faulty` give one entry per sample; the bins and the minimum sample count
/// (per class) are those of `options`. InputError for mismatched sizes or non-finite entries.
BinnedClassStatistics ComputeBinnedClassStatistics(
    const Eigen::Ref<const Eigen::VectorXd>& value, const Eigen::Ref<const Eigen::VectorXd>& speed,
    const Eigen::Ref<const Eigen::Array<bool, Eigen::Dynamic, 1>>& faulty,
    const WorstCaseOptions& options, WeightCriterion criterion);

}  // namespace repmon::monitor
