#include "repmon/monitor/cusum.hpp"

#include "repmon/error.hpp"
#include "special_functions.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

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
  if (!(std::isfinite(start) && start >= 0.0)) {
    if (why != nullptr) *why = "the CUSUM's start must be finite and >= 0";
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
  double g = options.start;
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

namespace {

// In-control ARL of the CUSUM by the Markov chain of Brook and Evans (1972) for steps
// X = s - drift with CDF `step_cdf`. States are intervals of width w = 2h/(2m-1); state 0 is the
// point mass at g = 0 (half width), state i > 0 is centred at i*w. Transition probabilities use
// the interval midpoints.
double ChainAverageRunLength(const std::function<double(double)>& step_cdf, double threshold,
                             int m) {
  const double w = 2.0 * threshold / (2.0 * m - 1.0);
  // A step from state i to state k crosses (k - i +- 0.5) w: the CDF is needed at 2m offsets
  // only, cdf_at[d + m] = F((d + 0.5) w) for d = -m .. m-1.
  std::vector<double> cdf_at(2 * static_cast<std::size_t>(m));
  for (int d = -m; d < m; ++d) cdf_at[static_cast<std::size_t>(d + m)] = step_cdf((d + 0.5) * w);
  Eigen::MatrixXd transition(m, m);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < m; ++k) {
      // State 0 collects every step that ends at or below w/2 (the reset to zero included).
      const auto d = static_cast<std::size_t>(k - i + m);
      transition(i, k) = cdf_at[d] - (k == 0 ? 0.0 : cdf_at[d - 1]);
    }
  }
  const Eigen::MatrixXd system = Eigen::MatrixXd::Identity(m, m) - transition;
  const Eigen::VectorXd run_lengths = system.partialPivLu().solve(Eigen::VectorXd::Ones(m));
  return run_lengths(0);
}

// 2^-40 of the first bracket: far below the chain's own discretisation error.
constexpr double kThresholdTolerance = 0x1p-40;

// The threshold whose ARL (by `arl_of(h)`, increasing in h) is `target`, to within `tolerance`
// of the first bracket [1e-6 scale, scale widened upwards]. Each ARL costs one LU of the chain's
// matrix, so the root is found by the Illinois variant of regula falsi on log ARL (close to
// linear in h), which needs about a third of the evaluations of bisection; a step that fails to
// halve the bracket (the empirical law makes ARL(h) a step function) is followed by a bisection.
double ThresholdFor(const std::function<double(double)>& arl_of, double scale, double target,
                    double tolerance) {
  if (!(target > 1.0)) throw InputError("cusum: the target run length must exceed 1");
  double lower = 1e-6 * scale;
  double upper = scale;
  const double shortest = arl_of(lower);
  if (!(shortest < target)) {
    // Printed as a double: with a large kappa it can exceed any integer type, or the chain's
    // matrix becomes singular (a step above the drift less likely than double precision).
    std::ostringstream message;
    message << std::setprecision(3) << "cusum: with this drift even a threshold near 0 runs ";
    if (std::isfinite(shortest)) {
      message << shortest << " increments";
    } else {
      message << "practically forever";
    }
    message << " on average before a false alarm, more than the target; ask for a longer run "
            << "length or use a smaller kappa";
    throw InputError(message.str());
  }
  const double log_target = std::log(target);
  double upper_arl = arl_of(upper);
  while (upper_arl < target) {
    upper *= 2.0;
    if (upper > 1e6 * scale) {
      throw InputError("cusum: no threshold reaches that run length (drift too small)");
    }
    upper_arl = arl_of(upper);
  }
  double f_lower = std::log(shortest) - log_target;   // < 0
  double f_upper = std::log(upper_arl) - log_target;  // >= 0, or +inf for a singular chain
  const double width = upper - lower;
  int kept = 0;  // -1: the last step moved `lower`, +1: `upper`
  bool bisect = !std::isfinite(f_upper);
  while (upper - lower > tolerance * width) {
    const double before = upper - lower;
    double h =
        bisect ? 0.5 * (lower + upper) : (lower * f_upper - upper * f_lower) / (f_upper - f_lower);
    if (!(h > lower && h < upper)) h = 0.5 * (lower + upper);
    const double f = std::log(arl_of(h)) - log_target;
    if (f < 0.0) {
      lower = h;
      f_lower = f;
      if (kept == -1) f_upper *= 0.5;  // `upper` kept twice: Illinois halves its value
      kept = -1;
    } else {
      upper = h;
      f_upper = f;
      if (kept == 1) f_lower *= 0.5;
      kept = 1;
    }
    bisect = !std::isfinite(f_upper) || upper - lower > 0.5 * before;
  }
  return 0.5 * (lower + upper);
}

}  // namespace

double GammaCusumAverageRunLength(double mean, double standard_deviation, double drift,
                                  double threshold, int states) {
  if (!(mean > 0.0) || !(standard_deviation > 0.0) || !(threshold > 0.0) || states < 2) {
    throw InputError("cusum: the gamma ARL needs mean > 0, sd > 0, threshold > 0, >= 2 states");
  }
  const double shape = mean * mean / (standard_deviation * standard_deviation);
  const double scale = standard_deviation * standard_deviation / mean;
  return ChainAverageRunLength(
      [&](double x) { return RegularisedGammaP(shape, (x + drift) / scale); }, threshold, states);
}

double GaussianCusumAverageRunLength(double mean, double standard_deviation, double drift,
                                     double threshold, int states) {
  if (!(standard_deviation > 0.0) || !(threshold > 0.0) || states < 2) {
    throw InputError("cusum: ARL needs sd > 0, threshold > 0 and >= 2 states");
  }
  const double shift = mean - drift;
  return ChainAverageRunLength(
      [&](double x) { return NormalCdf((x - shift) / standard_deviation); }, threshold, states);
}

double ThresholdForAverageRunLength(double mean, double standard_deviation, double drift,
                                    double target_run_length) {
  return ThresholdFor(
      [&](double h) { return GaussianCusumAverageRunLength(mean, standard_deviation, drift, h); },
      standard_deviation, target_run_length, kThresholdTolerance);
}

double EmpiricalCusumAverageRunLength(const Eigen::Ref<const Eigen::VectorXd>& sample, double drift,
                                      double threshold, int states) {
  if (sample.size() < 2 || !sample.allFinite() || !(threshold > 0.0) || states < 2) {
    throw InputError("cusum: ARL needs >= 2 finite increments, threshold > 0 and >= 2 states");
  }
  std::vector<double> steps(sample.data(), sample.data() + sample.size());
  for (double& s : steps) s -= drift;
  std::sort(steps.begin(), steps.end());
  if (!(steps.back() > 0.0)) {
    throw InputError(
        "cusum: no nominal increment exceeds the drift, so their own law never "
        "raises the CUSUM; the empirical design needs more nominal executions or a "
        "smaller kappa (or the gaussian design)");
  }
  const double n = static_cast<double>(steps.size());
  return ChainAverageRunLength(
      [&](double x) {
        return static_cast<double>(std::upper_bound(steps.begin(), steps.end(), x) -
                                   steps.begin()) /
               n;
      },
      threshold, states);
}

std::string ToString(ArlMethod method) {
  switch (method) {
    case ArlMethod::kGaussian:
      return "gaussian";
    case ArlMethod::kGamma:
      return "gamma";
    case ArlMethod::kResampled:
      return "resampled";
    case ArlMethod::kEmpirical:
      break;
  }
  return "empirical";
}

ArlMethod ParseArlMethod(std::string_view text) {
  for (ArlMethod m :
       {ArlMethod::kResampled, ArlMethod::kGamma, ArlMethod::kEmpirical, ArlMethod::kGaussian}) {
    if (text == ToString(m)) return m;
  }
  throw InputError("expected resampled, gamma, empirical or gaussian, found '" + std::string(text) +
                   "'");
}

namespace {

// The mean and sample sd of `nominal`, refusing fewer than 2 values, non-finite ones or no spread.
std::pair<double, double> MeanAndSd(const Eigen::VectorXd& nominal) {
  if (nominal.size() < 2 || !nominal.allFinite()) {
    throw InputError("cusum: the threshold design needs at least 2 finite nominal increments");
  }
  const double mean = nominal.mean();
  const double sd =
      std::sqrt((nominal.array() - mean).square().sum() / static_cast<double>(nominal.size() - 1));
  if (!(sd > 0.0)) throw InputError("cusum: the nominal increments have no spread");
  return {mean, sd};
}

// The CDF of one source's steps s - drift, as `method` models them.
std::function<double(double)> StepCdf(const IncrementSource& source, ArlMethod method) {
  // (Named copies, not structured bindings: clang 14 cannot capture those in a lambda.)
  const std::pair<double, double> moments = MeanAndSd(source.nominal);
  const double mean = moments.first;
  const double sd = moments.second;
  const double drift = source.drift;
  if (method == ArlMethod::kGaussian) {
    const double shift = mean - drift;
    return [shift, sd](double x) { return NormalCdf((x - shift) / sd); };
  }
  if (method == ArlMethod::kGamma) {
    if (!(source.nominal.minCoeff() >= 0.0)) {
      throw InputError("cusum: the gamma design needs non-negative increments");
    }
    const double shape = mean * mean / (sd * sd);
    const double scale = sd * sd / mean;
    return
        [shape, scale, drift](double x) { return RegularisedGammaP(shape, (x + drift) / scale); };
  }
  std::vector<double> steps(source.nominal.data(), source.nominal.data() + source.nominal.size());
  for (double& step : steps) step -= drift;
  std::sort(steps.begin(), steps.end());
  return [steps = std::move(steps)](double x) {
    return static_cast<double>(std::upper_bound(steps.begin(), steps.end(), x) - steps.begin()) /
           static_cast<double>(steps.size());
  };
}

// Whether some source's nominal increment exceeds its drift: otherwise their own law never
// raises the CUSUM, and no threshold has a finite empirical run length.
bool SomeStepExceedsItsDrift(const std::vector<IncrementSource>& sources) {
  for (const IncrementSource& source : sources) {
    if ((source.nominal.array() > source.drift).any()) return true;
  }
  return false;
}

}  // namespace

double DesignThreshold(const Eigen::Ref<const Eigen::VectorXd>& nominal, double drift,
                       double target_run_length, ArlMethod method, int states) {
  return DesignThreshold({IncrementSource{nominal, drift, 1.0}}, target_run_length, method, states);
}

double DesignThreshold(const std::vector<IncrementSource>& sources, double target_run_length,
                       ArlMethod method, int states) {
  if (sources.empty()) throw InputError("cusum: the threshold design needs nominal increments");
  if (method == ArlMethod::kResampled) {
    throw InputError(
        "cusum: the resampled design needs the executions the increments come from (repmon "
        "monitor has them); for increments alone use gamma, empirical or gaussian");
  }
  if (states < 2) throw InputError("cusum: the threshold design needs a chain of >= 2 states");
  double total_share = 0.0, scale = 0.0;
  std::vector<std::function<double(double)>> cdfs;
  for (const IncrementSource& source : sources) {
    if (!(source.share > 0.0) || !std::isfinite(source.drift)) {
      throw InputError("cusum: each source needs a positive share and a finite drift");
    }
    cdfs.push_back(StepCdf(source, method));
    scale = std::max(scale, MeanAndSd(source.nominal).second);
    total_share += source.share;
  }
  if (std::abs(total_share - 1.0) > 1e-9) throw InputError("cusum: the shares must sum to 1");
  if (method == ArlMethod::kEmpirical && !SomeStepExceedsItsDrift(sources)) {
    throw InputError(
        "cusum: no nominal increment exceeds the drift, so their own law never "
        "raises the CUSUM; the empirical design needs more nominal executions or a "
        "smaller kappa (or the gaussian design)");
  }
  const auto mixture = [&](double x) {
    double p = 0.0;
    for (std::size_t t = 0; t < cdfs.size(); ++t) p += sources[t].share * cdfs[t](x);
    return p;
  };
  return ThresholdFor([&](double h) { return ChainAverageRunLength(mixture, h, states); }, scale,
                      target_run_length, kThresholdTolerance);
}

}  // namespace repmon::monitor
