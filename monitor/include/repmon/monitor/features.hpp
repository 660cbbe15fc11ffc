#pragma once
// Scalar and vector features of one execution's signal: the classical condition-monitoring
// baselines a density distance is measured against (moments of the torque; the torque averaged
// in speed bins, a coarse friction curve, compared by a Mahalanobis distance).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace repmon::monitor {

/// Population moments of a signal.
struct SignalMoments {
  double mean = 0.0;
  double rms = 0.0;                 ///< sqrt(mean of the squares)
  double standard_deviation = 0.0;  ///< divided by n
  double kurtosis = 0.0;            ///< m4 / m2^2 (3 for a normal distribution; not the excess)
};

/// InputError for fewer than 2 samples, non-finite ones, or a signal without spread.
SignalMoments ComputeMoments(const Eigen::Ref<const Eigen::VectorXd>& samples);

/// Equal bins over [speed_min, speed_max].
struct SpeedBins {
  double speed_min = -100.0;  ///< rad/s
  double speed_max = 100.0;
  Eigen::Index bins = 8;
  /// A bin with fewer samples has no mean (NaN).
  Eigen::Index min_samples = 10;

  bool IsValid(std::string* why) const;
};

/// The mean of `value` over the samples whose `speed` falls in each bin (NaN where too few do).
/// InputError for mismatched sizes, non-finite entries or invalid bins.
Eigen::VectorXd SpeedBinnedMean(const Eigen::Ref<const Eigen::VectorXd>& value,
                                const Eigen::Ref<const Eigen::VectorXd>& speed,
                                const SpeedBins& bins);

/// The Mahalanobis distance sqrt((a - b)' S^-1 (a - b)) under the covariance S of a reference set
/// of feature vectors (say, the fault-free executions), over the components every reference
/// vector has and that vary among them (the others, NaN in some or the same in all, are left
/// out). The correlation matrix gets a ridge of
/// 1e-9, so that components that move together do not make it singular whatever their units.
class MahalanobisDistance {
 public:
  /// InputError for fewer than 2 vectors, vectors of different sizes, or no component left.
  explicit MahalanobisDistance(const std::vector<Eigen::VectorXd>& reference);
  /// NaN when a or b lacks one of the used components.
  double operator()(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  Eigen::Index Components() const { return static_cast<Eigen::Index>(used_.size()); }

 private:
  std::vector<Eigen::Index> used_;
  Eigen::MatrixXd inverse_;
};

/// out(i, k): the Mahalanobis distance between vectors i and k under the covariance of the other
/// n - 2 (over the components MahalanobisDistance would use for all n). Distances between
/// vectors inside the covariance's own sample are shorter than those to a vector outside it; a
/// design that resamples the commissioning executions needs the latter, as the monitored
/// executions see them. Exact, by two rank-one downdates of the sample's scatter matrix per pair
/// (O(n^2 + n d^2) for d components). InputError for fewer than d + 4 vectors or a pair without
/// which the covariance is singular.
Eigen::MatrixXd LeavePairOutMahalanobis(const std::vector<Eigen::VectorXd>& vectors);

}  // namespace repmon::monitor
