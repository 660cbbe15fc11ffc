#include "repmon/monitor/bandwidth.hpp"

#include "repmon/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace repmon::monitor {
namespace {

void CheckSamples(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  if (samples.size() < 2) {
    throw InputError("bandwidth: need at least 2 samples, got " + std::to_string(samples.size()));
  }
  if (!samples.allFinite()) throw InputError("bandwidth: samples must be finite");
}

// Quantile of the weighted empirical distribution, interpolated like R's type 7 for equal weights.
double WeightedQuantile(const std::vector<std::pair<double, double>>& sorted, double total,
                        double probability) {
  const auto n = sorted.size();
  // Position of each point on [0, 1]: (cumulative weight before it) / (total - its weight) is the
  // weighted analogue of (i)/(n-1); with equal weights it is exactly i/(n-1).
  double before = 0.0;
  std::vector<double> positions(n);
  const double last_weight = sorted.back().second;
  for (std::size_t i = 0; i < n; ++i) {
    positions[i] = before / (total - last_weight);
    before += sorted[i].second;
  }
  if (probability <= positions.front()) return sorted.front().first;
  for (std::size_t i = 1; i < n; ++i) {
    if (probability <= positions[i]) {
      const double span = positions[i] - positions[i - 1];
      const double t = span > 0.0 ? (probability - positions[i - 1]) / span : 1.0;
      return sorted[i - 1].first + t * (sorted[i].first - sorted[i - 1].first);
    }
  }
  return sorted.back().first;
}

}  // namespace

bool BandwidthSpec::IsValid(std::string* why) const {
  if (rule == BandwidthRule::kFixed && !(std::isfinite(fixed_value) && fixed_value > 0.0)) {
    if (why != nullptr) *why = "a fixed bandwidth must be a positive finite number";
    return false;
  }
  return true;
}

std::string BandwidthSpec::ToString() const {
  switch (rule) {
    case BandwidthRule::kNormal:
      return "normal";
    case BandwidthRule::kSilverman:
      return "silverman";
    case BandwidthRule::kScott:
      return "scott";
    case BandwidthRule::kSheatherJones:
      return "sj";
    case BandwidthRule::kFixed:
      break;
  }
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, fixed_value);
  return std::string(buffer, end);
}

BandwidthSpec ParseBandwidth(std::string_view text) {
  if (text == "normal") return {BandwidthRule::kNormal, 0.0};
  if (text == "silverman") return {BandwidthRule::kSilverman, 0.0};
  if (text == "scott") return {BandwidthRule::kScott, 0.0};
  if (text == "sj" || text == "sheather-jones") return {BandwidthRule::kSheatherJones, 0.0};
  double value = 0.0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) ||
      value <= 0.0) {
    throw InputError("expected normal, silverman, scott, sj or a positive number, found '" +
                         std::string(text) + "'",
                     ErrorPlace::Parameter("bandwidth"));
  }
  return {BandwidthRule::kFixed, value};
}

void CheckSampleWeights(const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Index count,
                        std::string_view who) {
  if (weights.size() == 0) return;
  if (weights.size() != count) {
    throw InputError(std::string(who) + ": expected " + std::to_string(count) +
                     " sample weights, got " + std::to_string(weights.size()));
  }
  if (!weights.allFinite() || (weights.array() < 0.0).any() || !(weights.sum() > 0.0)) {
    throw InputError(std::string(who) + ": sample weights must be finite, >= 0, positive sum");
  }
}

WeightedMoments ComputeWeightedMoments(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                       const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  const bool weighted = sample_weights.size() > 0;
  double total = 0.0;
  double total_sq = 0.0;
  double mean = 0.0;
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    const double w = weighted ? sample_weights(i) : 1.0;
    total += w;
    total_sq += w * w;
    mean += w * samples(i);
  }
  mean /= total;
  double sum_sq = 0.0;
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    const double w = weighted ? sample_weights(i) : 1.0;
    sum_sq += w * (samples(i) - mean) * (samples(i) - mean);
  }
  WeightedMoments moments;
  moments.effective_count = total * total / total_sq;
  const double denominator = total - total_sq / total;
  moments.standard_deviation = denominator > 0.0 ? std::sqrt(sum_sq / denominator) : 0.0;
  return moments;
}

SpreadStatistics ComputeSpread(const Eigen::Ref<const Eigen::VectorXd>& samples,
                               const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  CheckSamples(samples);
  const Eigen::Index n = samples.size();
  CheckSampleWeights(sample_weights, n, "bandwidth");
  const bool weighted = sample_weights.size() > 0;
  std::vector<std::pair<double, double>> sorted(static_cast<std::size_t>(n));
  double total = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = weighted ? sample_weights(i) : 1.0;
    sorted[static_cast<std::size_t>(i)] = {samples(i), w};
    total += w;
  }
  const WeightedMoments moments = ComputeWeightedMoments(samples, sample_weights);
  SpreadStatistics stats;
  stats.effective_count = moments.effective_count;
  stats.standard_deviation = moments.standard_deviation;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(
      std::remove_if(sorted.begin(), sorted.end(), [](const auto& p) { return p.second == 0.0; }),
      sorted.end());
  if (sorted.size() >= 2) {
    stats.interquartile_range =
        WeightedQuantile(sorted, total, 0.75) - WeightedQuantile(sorted, total, 0.25);
  }
  return stats;
}

double SelectBandwidth(const Eigen::Ref<const Eigen::VectorXd>& samples, const BandwidthSpec& spec,
                       const Eigen::Ref<const Eigen::VectorXd>& sample_weights) {
  std::string why;
  if (!spec.IsValid(&why)) throw InputError("bandwidth: " + why);
  if (spec.rule == BandwidthRule::kFixed) return spec.fixed_value;
  if (spec.rule == BandwidthRule::kSheatherJones) {
    if (sample_weights.size() > 0) {
      throw InputError("bandwidth: the Sheather-Jones rule does not take sample weights");
    }
    return SheatherJonesBandwidth(samples);
  }
  if (spec.rule == BandwidthRule::kNormal && sample_weights.size() == 0) {
    // The paper's rule on unweighted data needs one pass, not the sort behind the quantiles.
    CheckSamples(samples);
    return NormalRuleBandwidth(Summarize(samples));
  }
  double scale = 0.0;
  double count = 0.0;
  {
    const SpreadStatistics stats = ComputeSpread(samples, sample_weights);
    count = stats.effective_count;
    scale = stats.standard_deviation;
    if (spec.rule != BandwidthRule::kNormal && stats.interquartile_range > 0.0) {
      scale = std::min(scale, stats.interquartile_range / 1.34);
    }
  }
  if (!(scale > 0.0)) {
    throw InputError("bandwidth: the samples have no spread (constant data)");
  }
  const double factor = spec.rule == BandwidthRule::kSilverman ? 0.9 : 1.06;
  return factor * scale * std::pow(count, -0.2);
}

SampleSummary Summarize(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  SampleSummary summary;
  summary.count = samples.size();
  if (summary.count == 0) return summary;
  // Eigen's reductions vectorise (they may reassociate); a hand-written fused loop does not
  // without -ffast-math, and costs more than these five vectorised passes.
  summary.all_finite = samples.allFinite();
  if (!summary.all_finite) return summary;
  summary.min = samples.minCoeff();
  summary.max = samples.maxCoeff();
  summary.mean = samples.mean();
  if (summary.count > 1) {
    summary.standard_deviation = std::sqrt((samples.array() - summary.mean).square().sum() /
                                           static_cast<double>(summary.count - 1));
  }
  return summary;
}

double NormalRuleBandwidth(const SampleSummary& summary) {
  if (summary.count < 2) {
    throw InputError("bandwidth: need at least 2 samples, got " + std::to_string(summary.count));
  }
  if (!summary.all_finite) throw InputError("bandwidth: samples must be finite");
  if (!(summary.standard_deviation > 0.0)) {
    throw InputError("bandwidth: the samples have no spread (constant data)");
  }
  return 1.06 * summary.standard_deviation * std::pow(static_cast<double>(summary.count), -0.2);
}

namespace {

/// The samples binned, and the number of sample pairs whose bins lie k apart, from which the
/// Sheather-Jones functionals are estimated in O(bins^2) instead of O(n^2).
class BinnedPairs {
 public:
  BinnedPairs(const Eigen::Ref<const Eigen::VectorXd>& samples, int bins)
      : n_(static_cast<double>(samples.size())) {
    const double lo = samples.minCoeff();
    const double range = (samples.maxCoeff() - lo) * 1.01;
    if (!(range > 0.0)) throw InputError("bandwidth: the samples have no spread");
    bin_width_ = range / bins;
    std::vector<double> occupancy(static_cast<std::size_t>(bins), 0.0);
    for (Eigen::Index i = 0; i < samples.size(); ++i) {
      auto bin = static_cast<std::size_t>((samples(i) - lo) / bin_width_);
      occupancy[std::min(bin, occupancy.size() - 1)] += 1.0;
    }
    pair_counts_.assign(occupancy.size(), 0.0);
    for (std::size_t a = 0; a < occupancy.size(); ++a) {
      if (occupancy[a] == 0.0) continue;
      pair_counts_[0] += occupancy[a] * (occupancy[a] - 1.0) / 2.0;
      for (std::size_t b = a + 1; b < occupancy.size(); ++b) {
        pair_counts_[b - a] += occupancy[a] * occupancy[b];
      }
    }
  }

  /// Estimate of the integrated squared 2nd density derivative at pilot bandwidth h.
  double Phi4(double h) const {
    const double sum = Sum(h, [](double d) { return d * d - 6.0 * d + 3.0; });
    return (2.0 * sum + n_ * 3.0) / (n_ * (n_ - 1.0) * std::pow(h, 5.0) * kSqrt2Pi);
  }
  /// The same for the 3rd derivative.
  double Phi6(double h) const {
    const double sum = Sum(h, [](double d) { return d * d * d - 15.0 * d * d + 45.0 * d - 15.0; });
    return (2.0 * sum - 15.0 * n_) / (n_ * (n_ - 1.0) * std::pow(h, 7.0) * kSqrt2Pi);
  }
  double count() const { return n_; }

 private:
  static constexpr double kMaxDelta = 1000.0;  // exp(-500) is far below double resolution
  static inline const double kSqrt2Pi = std::sqrt(2.0 * std::numbers::pi);

  /// Sum over bin separations k of exp(-d/2) polynomial(d) pair_counts[k], d = (k step / h)^2.
  template <typename Polynomial>
  double Sum(double h, Polynomial polynomial) const {
    double sum = 0.0;
    for (std::size_t k = 0; k < pair_counts_.size(); ++k) {
      double delta = static_cast<double>(k) * bin_width_ / h;
      delta *= delta;
      if (delta >= kMaxDelta) break;
      sum += std::exp(-delta / 2.0) * polynomial(delta) * pair_counts_[k];
    }
    return sum;
  }

  double n_;
  double bin_width_ = 0.0;
  std::vector<double> pair_counts_;
};

/// The root of `equation` near h_max: bracketed by widening [0.1 h_max, h_max] as R's bw.SJ
/// does, then bisected to a tolerance far below R's (0.1 * lower), so results are reproducible
/// to print.
template <typename Equation>
double SolveForBandwidth(const Equation& equation, double h_max) {
  double lower = 0.1 * h_max;
  double upper = h_max;
  for (int attempt = 1; equation(lower) * equation(upper) > 0.0; ++attempt) {
    if (attempt > 99) {
      throw InputError("bandwidth: Sheather-Jones found no root in its search interval");
    }
    if (attempt % 2 == 1) {
      upper *= 1.2;
    } else {
      lower /= 1.2;
    }
  }
  double f_lower = equation(lower);
  for (int iteration = 0; iteration < 200 && upper - lower > 1e-12 * upper; ++iteration) {
    const double mid = 0.5 * (lower + upper);
    const double f_mid = equation(mid);
    if ((f_mid < 0.0) == (f_lower < 0.0)) {
      lower = mid;
      f_lower = f_mid;
    } else {
      upper = mid;
    }
  }
  return 0.5 * (lower + upper);
}

}  // namespace

double SheatherJonesBandwidth(const Eigen::Ref<const Eigen::VectorXd>& samples, int bins) {
  CheckSamples(samples);
  if (bins < 2) throw InputError("bandwidth: Sheather-Jones needs at least 2 bins");
  const BinnedPairs pairs(samples, bins);
  const double n = pairs.count();
  const SpreadStatistics stats = ComputeSpread(samples, Eigen::VectorXd());
  double scale = stats.standard_deviation;
  if (stats.interquartile_range > 0.0) scale = std::min(scale, stats.interquartile_range / 1.349);
  // Pilot bandwidths for phi4 and phi6 from the normal reference (Sheather and Jones, 1991).
  const double a = 1.24 * scale * std::pow(n, -1.0 / 7.0);
  const double b = 1.23 * scale * std::pow(n, -1.0 / 9.0);
  const double c1 = 1.0 / (2.0 * std::sqrt(std::numbers::pi) * n);
  const double td = -pairs.Phi6(b);
  if (!std::isfinite(td) || td <= 0.0) {
    throw InputError("bandwidth: sample too sparse for the Sheather-Jones rule");
  }
  const double alpha2 = 1.357 * std::pow(pairs.Phi4(a) / td, 1.0 / 7.0);
  if (!std::isfinite(alpha2)) {
    throw InputError("bandwidth: sample too sparse for the Sheather-Jones rule");
  }
  auto equation = [&](double h) {
    return std::pow(c1 / pairs.Phi4(alpha2 * std::pow(h, 5.0 / 7.0)), 0.2) - h;
  };
  return SolveForBandwidth(equation, 1.144 * scale * std::pow(n, -0.2));
}

}  // namespace repmon::monitor
