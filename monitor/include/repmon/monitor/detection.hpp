#pragma once
// Detection performance of a distance used as a test statistic between two classes (Sec. 4.1,
// Fig. 6): H0 = both executions from the same class, H1 = one from each.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "repmon/monitor/density.hpp"
#include "repmon/monitor/distance.hpp"

namespace repmon::monitor {

/// Distances over all unordered pairs: same-class pairs (H0) and cross-class pairs (H1).
struct PairDistances {
  Eigen::VectorXd same_class;   ///< M0(M0-1)/2 + M1(M1-1)/2 values
  Eigen::VectorXd cross_class;  ///< M0 * M1 values
};

/// When `stop` is given and becomes true, throws Interrupted between two rows of pairs (at most
/// M0 + M1 distances apart), so that a long evaluation answers a signal.
PairDistances ComputePairDistances(std::span<const DensityEstimate> class0,
                                   std::span<const DensityEstimate> class1,
                                   Metric metric = Metric::kHellinger,
                                   const std::atomic<bool>* stop = nullptr);

/// The same for any distance: `distance(a, b)` between executions numbered class 0 first (0 to
/// class0_size - 1), then class 1; for signals that are not 1-D estimates (2-D ones, features).
PairDistances ComputePairDistances(std::size_t class0_size, std::size_t class1_size,
                                   const std::function<double(std::size_t, std::size_t)>& distance,
                                   const std::atomic<bool>* stop = nullptr);

struct DetectionOptions {
  double false_alarm_probability = 0.01;  ///< Pf, in (0, 1)
  double confidence_level = 0.95;         ///< of the Wilson interval for Pd, in (0, 1)
  Eigen::Index roc_points = 201;          ///< thresholds on the reported ROC curve (>= 2)

  bool IsValid(std::string* why) const;
};

struct DetectionPerformance {
  double false_alarm_probability = 0.0;  ///< the achieved Pf (<= the target)
  double threshold = 0.0;                ///< decide H1 when distance > threshold
  double detection_probability = 0.0;    ///< Pd at that threshold
  double pd_lower = 0.0;                 ///< Wilson interval for Pd
  double pd_upper = 0.0;
  double auc = 0.0;        ///< area under the ROC: P(H1 > H0) + P(tie)/2
  Eigen::VectorXd roc_pf;  ///< ROC curve, Pf ascending
  Eigen::VectorXd roc_pd;
  Eigen::Index h0_count = 0;
  Eigen::Index h1_count = 0;
};

/// From samples of the statistic under H0 and H1 (each non-empty, finite). The threshold is the
/// smallest observed H0 value whose exceedance fraction is at most Pf. The Wilson interval treats
/// the H1 values as independent, which pairwise distances are not: read it as a lower bound on
/// the uncertainty.
DetectionPerformance EvaluateDetection(const Eigen::Ref<const Eigen::VectorXd>& h0,
                                       const Eigen::Ref<const Eigen::VectorXd>& h1,
                                       const DetectionOptions& options = {});

/// Wilson score interval for a binomial proportion of `successes` in `trials`.
std::pair<double, double> WilsonInterval(double successes, double trials, double confidence);

/// The exact (Garwood) interval for the mean of a Poisson count `count` at `confidence`: the
/// lower end solves P(X >= count) = (1 - confidence)/2 (0 for a count of 0), the upper end
/// P(X <= count) = (1 - confidence)/2, each through the gamma function's relation to the Poisson
/// distribution. Divide by the exposure for a rate.
std::pair<double, double> PoissonMeanInterval(long count, double confidence);

/// Inverse of the standard normal distribution function (Acklam's algorithm, refined by one
/// Halley step; relative error below 1e-13).
double NormalQuantile(double probability);

/// The sample quantile at probability p (in [0, 1]) of non-empty sorted values, interpolated
/// linearly (R's type 7); between an infinite value and another it is the infinite one, not
/// NaN (a run length without alarms, a design without a threshold).
double SortedQuantile(const std::vector<double>& sorted, double p);

}  // namespace repmon::monitor
