#include "repmon/monitor/sech_tanh_fit.hpp"

#include "repmon/error.hpp"

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace repmon::monitor {
namespace {

struct SechTanhResidual {
  SechTanhResidual(double speed, double weight, double scale)
      : speed_(speed), weight_(weight), scale_(scale) {}

  template <typename T>
  bool operator()(const T* const alpha, const T* const beta, const T* const amplitude,
                  T* residual) const {
    using std::cosh;
    using std::tanh;
    const T model = amplitude[0] * tanh(alpha[0] * speed_) / cosh(beta[0] * speed_);
    residual[0] = scale_ * (model - weight_);
    return true;
  }

 private:
  double speed_;
  double weight_;
  double scale_;
};

}  // namespace

bool SechTanhFitOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(initial_alpha > 0.0 && initial_beta > 0.0 && std::isfinite(initial_alpha) &&
        std::isfinite(initial_beta))) {
    return fail("initial alpha and beta must be positive");
  }
  if (!(std::isfinite(initial_amplitude) && initial_amplitude != 0.0)) {
    return fail("initial amplitude must be finite and non-zero");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return true;
}

std::string SechTanhFitSummary::BriefReport() const {
  std::ostringstream out;
  out << "sech-tanh fit: alpha " << weighting.alpha << " +- " << alpha_stderr << ", beta "
      << weighting.beta << " +- " << beta_stderr << ", amplitude " << weighting.amplitude
      << "; cost " << initial_cost << " -> " << final_cost << " over " << point_count << " points, "
      << iterations << " iterations, " << termination;
  return out.str();
}

SechTanhFitSummary FitSechTanh(const Eigen::Ref<const Eigen::VectorXd>& speed,
                               const Eigen::Ref<const Eigen::VectorXd>& weight,
                               const SechTanhFitOptions& options,
                               const Eigen::Ref<const Eigen::VectorXd>& point_weights) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("sech-tanh fit: " + why);
  if (speed.size() != weight.size()) {
    throw InputError("sech-tanh fit: expected " + std::to_string(speed.size()) + " weights, got " +
                     std::to_string(weight.size()));
  }
  if (point_weights.size() != 0 && point_weights.size() != speed.size()) {
    throw InputError("sech-tanh fit: expected " + std::to_string(speed.size()) +
                     " point weights, got " + std::to_string(point_weights.size()));
  }
  double alpha = options.initial_alpha;
  double beta = options.initial_beta;
  double amplitude = options.initial_amplitude;
  ceres::Problem problem;
  Eigen::Index used = 0;
  for (Eigen::Index i = 0; i < speed.size(); ++i) {
    const double scale = point_weights.size() == 0 ? 1.0 : std::sqrt(point_weights(i));
    if (!std::isfinite(speed(i)) || !std::isfinite(weight(i)) || !std::isfinite(scale)) continue;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SechTanhResidual, 1, 1, 1, 1>(
                                 new SechTanhResidual(speed(i), weight(i), scale)),
                             nullptr, &alpha, &beta, &amplitude);
    ++used;
  }
  const int parameter_count = options.fit_amplitude ? 3 : 2;
  if (used < parameter_count + 1) {
    throw InputError("sech-tanh fit: need at least " + std::to_string(parameter_count + 1) +
                     " finite points, got " + std::to_string(used));
  }
  problem.SetParameterLowerBound(&alpha, 0, 0.0);
  problem.SetParameterLowerBound(&beta, 0, 0.0);
  if (!options.fit_amplitude) problem.SetParameterBlockConstant(&amplitude);

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.num_threads = 1;  // results must not depend on the machine
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  SechTanhFitSummary summary;
  summary.weighting = {alpha, beta, amplitude};
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.point_count = used;
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  summary.message = ceres_summary.message;
  summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  summary.solve_seconds = ceres_summary.total_time_in_seconds;
  summary.ceres_brief_report = ceres_summary.BriefReport();

  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  summary.alpha_stderr = summary.beta_stderr = summary.amplitude_stderr = kNan;
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;  // keep rank-deficient directions out, report NaN
  covariance_options.num_threads = 1;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {&alpha, &alpha}, {&beta, &beta}, {&amplitude, &amplitude}};
  if (!options.fit_amplitude) blocks.pop_back();
  if (covariance.Compute(blocks, &problem)) {
    const double dof = static_cast<double>(used - parameter_count);
    const double residual_variance = 2.0 * summary.final_cost / dof;
    auto stderr_of = [&](const double* block) {
      double value = 0.0;
      covariance.GetCovarianceBlock(block, block, &value);
      return std::sqrt(std::max(0.0, value) * residual_variance);
    };
    summary.alpha_stderr = stderr_of(&alpha);
    summary.beta_stderr = stderr_of(&beta);
    if (options.fit_amplitude) summary.amplitude_stderr = stderr_of(&amplitude);
  }
  return summary;
}

}  // namespace repmon::monitor
