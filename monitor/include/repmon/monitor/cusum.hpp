#pragma once
// One-sided CUSUM over a sequence of increments (the paper's Algorithm 1, Eqs. 6-8).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace repmon::monitor {

/// The drift nu = mu + kappa * sigma of Eq. 8.
struct Drift {
  double mean = 0.0;                ///< mu of the nominal increments
  double standard_deviation = 0.0;  ///< sigma (sample standard deviation, n - 1)
  double kappa = 3.0;
  double Value() const { return mean + kappa * standard_deviation; }
};

/// Drift from the first `count` values of `increments` (>= 2 of them, all finite).
Drift DriftFromNominal(const Eigen::Ref<const Eigen::VectorXd>& increments, Eigen::Index count,
                       double kappa = 3.0);

/// States of the Markov chain that gives a CUSUM's average run length (Brook and Evans): each
/// evaluation solves a linear system of this size, so its cost grows with the cube.
inline constexpr int kDefaultChainStates = 400;

struct CusumOptions {
  /// Alarm when the statistic exceeds this; empty: no alarms are raised.
  std::optional<double> threshold;
  /// Restart the statistic from 0 after each alarm (off: the paper's Algorithm 1 as printed).
  bool reset_after_alarm = false;
  /// g before the first increment: 0 in Algorithm 1; an online monitor's value so far.
  double start = 0.0;

  bool IsValid(std::string* why) const;
};

struct CusumResult {
  Eigen::VectorXd statistic;                     ///< g_j for each input value
  Eigen::Matrix<bool, Eigen::Dynamic, 1> alarm;  ///< g_j > threshold
  Eigen::VectorXd drift;                         ///< the drift used at each step
  std::optional<Eigen::Index> first_alarm;       ///< index of the first alarm, if any
  Eigen::Index alarm_count = 0;

  std::string BriefReport() const;
};

/// g_j = max(0, g_(j-1) + s_j - nu), g_(-1) = 0, with one drift for every step.
CusumResult RunCusum(const Eigen::Ref<const Eigen::VectorXd>& increments, double drift,
                     const CusumOptions& options = {});

/// The same with a drift per step, e.g. nu(f_j) of the task that produced s_j (Sec. 3.1).
CusumResult RunCusum(const Eigen::Ref<const Eigen::VectorXd>& increments,
                     const Eigen::Ref<const Eigen::VectorXd>& drift_per_step,
                     const CusumOptions& options = {});

/// Average run length to the first alarm of a CUSUM on i.i.d. Gaussian increments
/// N(mean, sd^2) with drift nu and threshold h, by the Markov-chain method of Brook and Evans
/// (1972) with `states` states on [0, h].
double GaussianCusumAverageRunLength(double mean, double standard_deviation, double drift,
                                     double threshold, int states = kDefaultChainStates);

/// The threshold h whose in-control average run length (Gaussian increments) equals `target`.
double ThresholdForAverageRunLength(double mean, double standard_deviation, double drift,
                                    double target_run_length);

/// The same chain for increments drawn i.i.d. from `sample` itself (each value with probability
/// 1/n): no assumption on their law, which for Hellinger increments is positive and skewed.
double EmpiricalCusumAverageRunLength(const Eigen::Ref<const Eigen::VectorXd>& sample, double drift,
                                      double threshold, int states = kDefaultChainStates);

/// The same chain for gamma-distributed increments with this mean and sd (moment fit): positive
/// and right-skewed like Hellinger increments, with a tail beyond the largest one seen.
double GammaCusumAverageRunLength(double mean, double standard_deviation, double drift,
                                  double threshold, int states = kDefaultChainStates);

/// How the threshold design models the in-control increments.
enum class ArlMethod {
  /// In-control streams resampled from the commissioning executions themselves
  /// (threshold_design.hpp): the 1-dependence of consecutive increments and their law as they
  /// are. Needs the executions' distances, so the i.i.d. designs below refuse it. The default of
  /// the pipeline.
  kResampled,
  kGamma,      ///< a gamma law fitted to the nominal increments by their mean and sd
  kEmpirical,  ///< their own distribution (distribution-free; needs some above the drift)
  kGaussian,   ///< N(mean, sd^2) of the nominal increments
};
std::string ToString(ArlMethod method);
/// "resampled", "gamma", "empirical" or "gaussian".
ArlMethod ParseArlMethod(std::string_view text);

/// The threshold h at which the CUSUM with `drift` runs `target_run_length` increments on average
/// before a false alarm, when the increments behave like `nominal` (>= 2, with spread), by the
/// chain with `states` states (at least 2). ArlMethod::kResampled is refused: increments alone do
/// not say which executions they came from.
double DesignThreshold(const Eigen::Ref<const Eigen::VectorXd>& nominal, double drift,
                       double target_run_length, ArlMethod method,
                       int states = kDefaultChainStates);

/// One stream of in-control increments where several tasks interleave (Sec. 3.2): a task's
/// nominal increments, the drift its steps are measured against, and its share of all steps.
struct IncrementSource {
  Eigen::VectorXd nominal;
  double drift = 0.0;
  double share = 1.0;
};

/// The same for steps that come from these sources in random order, a step from source t with
/// probability share_t (the shares sum to 1): the chain's step law is the mixture of the
/// sources' laws s - drift_t, each modelled as `method` says. One source of share 1 gives
/// exactly the single-source threshold.
double DesignThreshold(const std::vector<IncrementSource>& sources, double target_run_length,
                       ArlMethod method, int states = kDefaultChainStates);

}  // namespace repmon::monitor
