#include "repmon/monitor/cusum.hpp"

#include "repmon/error.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace repmon::monitor {
namespace {

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

}  // namespace

Drift DriftFromNominal(const Eigen::Ref<const Eigen::VectorXd>& increments, Eigen::Index count,
                       double kappa) {
  if (count < 2) {
    throw InputError("cusum: the drift needs at least 2 nominal increments, got " +
                     std::to_string(count));
  }
  if (count > increments.size()) {
    throw InputError("cusum: asked for " + std::to_string(count) + " nominal increments, only " +
                     std::to_string(increments.size()) + " available");
  }
  if (!std::isfinite(kappa)) throw InputError("cusum: kappa must be finite");
  const auto nominal = increments.head(count);
  if (!nominal.allFinite()) throw InputError("cusum: nominal increments must be finite");
  Drift drift;
  drift.kappa = kappa;
  drift.mean = nominal.mean();
  drift.standard_deviation =
      std::sqrt((nominal.array() - drift.mean).square().sum() / static_cast<double>(count - 1));
  return drift;
}

bool CusumOptions::IsValid(std::string* why) const {
  if (threshold && !(std::isfinite(*threshold) && *threshold >= 0.0)) {
    if (why != nullptr) *why = "the CUSUM threshold must be finite and >= 0";
    return false;
  }
  return true;
}

std::string CusumResult::BriefReport() const {
  std::ostringstream out;
  out << "CUSUM over " << statistic.size() << " increments: ";
  if (first_alarm) {
    out << alarm_count << " alarm(s), first at index " << *first_alarm;
  } else {
    out << "no alarm";
  }
  if (statistic.size() > 0) out << ", final statistic " << statistic(statistic.size() - 1);
  return out.str();
}

CusumResult RunCusum(const Eigen::Ref<const Eigen::VectorXd>& increments, double drift,
                     const CusumOptions& options) {
  return RunCusum(increments, Eigen::VectorXd::Constant(increments.size(), drift), options);
}

CusumResult RunCusum(const Eigen::Ref<const Eigen::VectorXd>& increments,
                     const Eigen::Ref<const Eigen::VectorXd>& drift_per_step,
                     const CusumOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("cusum: " + why);
  if (drift_per_step.size() != increments.size()) {
    throw InputError("cusum: expected " + std::to_string(increments.size()) + " drifts, got " +
                     std::to_string(drift_per_step.size()));
  }
  for (Eigen::Index j = 0; j < increments.size(); ++j) {
    if (!std::isfinite(increments(j)) || !std::isfinite(drift_per_step(j))) {
      throw InputError("cusum: value or drift at index " + std::to_string(j) + " is not finite");
    }
  }
  CusumResult result;
  const Eigen::Index n = increments.size();
  result.statistic.resize(n);
  result.alarm.resize(n);
  result.drift = drift_per_step;
  double g = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    g = std::max(0.0, g + increments(j) - drift_per_step(j));
    result.statistic(j) = g;
    const bool alarm = options.threshold && g > *options.threshold;
    result.alarm(j) = alarm;
    if (alarm) {
      ++result.alarm_count;
      if (!result.first_alarm) result.first_alarm = j;
      if (options.reset_after_alarm) g = 0.0;
    }
  }
  return result;
}

double GaussianCusumAverageRunLength(double mean, double standard_deviation, double drift,
                                     double threshold, int states) {
  if (!(standard_deviation > 0.0) || !(threshold > 0.0) || states < 2) {
    throw InputError("cusum: ARL needs sd > 0, threshold > 0 and >= 2 states");
  }
  // States are intervals of width w = 2h/(2m-1); state 0 is the point mass at g = 0 (half width),
  // state i > 0 is centred at i*w. Transition probabilities use the interval midpoints.
  const int m = states;
  const double w = 2.0 * threshold / (2.0 * m - 1.0);
  const double shift = mean - drift;
  Eigen::MatrixXd transition(m, m);
  for (int i = 0; i < m; ++i) {
    const double from = i * w;
    for (int k = 0; k < m; ++k) {
      // State 0 collects every step that ends at or below w/2 (the reset to zero included).
      const double upper = (k + 0.5) * w;
      const double p_upper = NormalCdf((upper - from - shift) / standard_deviation);
      const double p_lower =
          k == 0 ? 0.0 : NormalCdf(((k - 0.5) * w - from - shift) / standard_deviation);
      transition(i, k) = p_upper - p_lower;
    }
  }
  const Eigen::MatrixXd system = Eigen::MatrixXd::Identity(m, m) - transition;
  const Eigen::VectorXd run_lengths = system.partialPivLu().solve(Eigen::VectorXd::Ones(m));
  return run_lengths(0);
}

double ThresholdForAverageRunLength(double mean, double standard_deviation, double drift,
                                    double target_run_length) {
  if (!(target_run_length > 1.0)) {
    throw InputError("cusum: the target run length must exceed 1");
  }
  double lower = 1e-6 * standard_deviation;
  double upper = standard_deviation;
  while (GaussianCusumAverageRunLength(mean, standard_deviation, drift, upper) <
         target_run_length) {
    upper *= 2.0;
    if (upper > 1e6 * standard_deviation) {
      throw InputError("cusum: no threshold reaches that run length (drift too small)");
    }
  }
  for (int iteration = 0; iteration < 80; ++iteration) {
    const double mid = 0.5 * (lower + upper);
    if (GaussianCusumAverageRunLength(mean, standard_deviation, drift, mid) < target_run_length) {
      lower = mid;
    } else {
      upper = mid;
    }
  }
  return 0.5 * (lower + upper);
}

}  // namespace repmon::monitor
