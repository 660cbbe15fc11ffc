#pragma once
// Discriminant weights from synchronised runs of a fault-free and a faulty class (Sec. 4.1).

#include <Eigen/Core>
#include <string>

namespace repmon::monitor {

/// Per-sample mean m_i and variance s_i over the runs of one class (Eqs. 12-16). The variance
/// divides by the number of runs, as the paper's Eq. 15 does.
struct ClassStatistics {
  Eigen::VectorXd mean;
  Eigen::VectorXd variance;
  Eigen::Index run_count = 0;
};

/// `runs` holds one run per row, synchronised sample by sample (at least 2 rows).
ClassStatistics ComputeClassStatistics(const Eigen::Ref<const Eigen::MatrixXd>& runs);

/// w proportional to m^1 - m^0, scaled to unit Euclidean length (Eq. 14).
Eigen::VectorXd MeanDifferenceWeights(const ClassStatistics& fault_free,
                                      const ClassStatistics& faulty);

/// w_i = (m^1_i - m^0_i) / (s^1_i + s^0_i) (Eq. 19). Total variances below `variance_floor`
/// are raised to it so that noise-free samples do not divide by zero.
Eigen::VectorXd FisherWeights(const ClassStatistics& fault_free, const ClassStatistics& faulty,
                              double variance_floor = 1e-12);

/// The most speed bins of a worst-case envelope: each bin is one point of the weighting's fit,
/// and more bins than samples leave most of them empty.
inline constexpr Eigen::Index kMaxWorstCaseBins = 100'000;

struct WorstCaseOptions {
  double speed_min = -300.0;  ///< rad/s; samples outside [speed_min, speed_max] are left out
  double speed_max = 300.0;
  Eigen::Index bins = 60;
  /// Bins with fewer samples are reported empty (NaN) rather than estimated from too few.
  Eigen::Index min_samples_per_bin = 5;
  double variance_floor = 1e-12;

  bool IsValid(std::string* why) const;
};

/// The worst-case estimate of the paper's Fig. 5 over speed bins: in each bin the largest total
/// variance s^1 + s^0 and the mean difference m^1 - m^0 closest to zero, and their ratio.
struct WorstCaseEnvelope {
  Eigen::VectorXd bin_center;       ///< rad/s
  Eigen::VectorXd mean_difference;  ///< m^1 - m^0 closest to zero in the bin
  Eigen::VectorXd total_variance;   ///< largest s^1 + s^0 in the bin
  Eigen::VectorXd weight;           ///< mean_difference / total_variance
  Eigen::VectorXi sample_count;     ///< samples that fell in the bin
};

/// `speed` gives the speed at each synchronised sample (for example the mean over all runs).
WorstCaseEnvelope ComputeWorstCaseEnvelope(const ClassStatistics& fault_free,
                                           const ClassStatistics& faulty,
                                           const Eigen::Ref<const Eigen::VectorXd>& speed,
                                           const WorstCaseOptions& options = {});

}  // namespace repmon::monitor
