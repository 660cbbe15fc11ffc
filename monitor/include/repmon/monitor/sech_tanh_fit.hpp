#pragma once
// Nonlinear least-squares fit of the sech-tanh weighting to discriminant weights (Eq. 21).

#include <Eigen/Core>
#include <string>

#include "repmon/monitor/weighting.hpp"

namespace repmon::monitor {

struct SechTanhFitOptions {
  double initial_alpha = 1e-2;  ///< s/rad
  double initial_beta = 5e-2;   ///< s/rad
  double initial_amplitude = 1.0;
  /// Fit amplitude * sech(beta v) tanh(alpha v); off: amplitude stays at initial_amplitude.
  bool fit_amplitude = true;
  int max_iterations = 500;
  double function_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double gradient_tolerance = 1e-14;

  bool IsValid(std::string* why) const;
};

struct SechTanhFitSummary {
  SechTanhWeighting weighting;  ///< the fitted alpha, beta (and amplitude)
  /// Standard errors from Ceres' covariance of the parameters, scaled by the residual variance
  /// 2 cost / (n - p). NaN where the covariance is rank deficient.
  double alpha_stderr = 0.0;
  double beta_stderr = 0.0;
  double amplitude_stderr = 0.0;
  double initial_cost = 0.0;  ///< 1/2 sum of squared residuals, Ceres' convention
  double final_cost = 0.0;
  Eigen::Index point_count = 0;
  bool converged = false;
  std::string termination;  ///< Ceres' termination type
  std::string message;      ///< Ceres' message
  int iterations = 0;
  double solve_seconds = 0.0;
  std::string ceres_brief_report;

  std::string BriefReport() const;
};

/// Fits to the points (speed_i, weight_i); non-finite points are skipped, at least 3 remain.
/// `point_weights` (optional) weights each squared residual.
SechTanhFitSummary FitSechTanh(
    const Eigen::Ref<const Eigen::VectorXd>& speed, const Eigen::Ref<const Eigen::VectorXd>& weight,
    const SechTanhFitOptions& options = {},
    const Eigen::Ref<const Eigen::VectorXd>& point_weights = Eigen::VectorXd());

}  // namespace repmon::monitor
