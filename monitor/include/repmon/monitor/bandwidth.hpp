#pragma once
// Bandwidth selection for Gaussian-kernel density estimates.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace repmon::monitor {

enum class BandwidthRule {
  kNormal,         ///< 1.06 * sd * n^(-1/5): the paper's rule, optimal for Gaussian data
  kSilverman,      ///< 0.9 * min(sd, IQR/1.34) * n^(-1/5)
  kScott,          ///< 1.06 * min(sd, IQR/1.34) * n^(-1/5)
  kSheatherJones,  ///< Sheather-Jones (1991) solve-the-equation plug-in
  kFixed,          ///< a given value
};

struct BandwidthSpec {
  BandwidthRule rule = BandwidthRule::kNormal;
  double fixed_value = 0.0;  ///< used only with kFixed; must be > 0

  bool IsValid(std::string* why) const;
  /// "normal", "silverman", "scott", "sj", or the fixed value itself.
  std::string ToString() const;
};

/// Parses "normal", "silverman", "scott", "sj" (or "sheather-jones") or a positive number.
/// Throws repmon::InputError with a message that names the text found.
BandwidthSpec ParseBandwidth(std::string_view text);

/// The bandwidth the rule gives for `samples`. With non-empty `sample_weights` (same size,
/// non-negative, positive sum), sd and quantiles are weighted and n is Kish's effective size
/// (sum w)^2 / sum w^2. Sheather-Jones does not take weights. Throws repmon::InputError on
/// fewer than 2 samples, non-finite values, or data without spread.
double SelectBandwidth(const Eigen::Ref<const Eigen::VectorXd>& samples, const BandwidthSpec& spec,
                       const Eigen::Ref<const Eigen::VectorXd>& sample_weights = Eigen::VectorXd());

/// The Sheather-Jones plug-in bandwidth, evaluated as R's bw.SJ(method = "ste") does: the
/// density functionals are computed from pair counts over `bins` equal bins of the data range.
double SheatherJonesBandwidth(const Eigen::Ref<const Eigen::VectorXd>& samples, int bins = 1000);

/// Count, range, mean and sample standard deviation (n - 1, two-pass), and whether every value
/// is finite (when not, the other fields are left at zero).
struct SampleSummary {
  Eigen::Index count = 0;
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
  double standard_deviation = 0.0;
  bool all_finite = true;
};
SampleSummary Summarize(const Eigen::Ref<const Eigen::VectorXd>& samples);

/// The normal-rule bandwidth 1.06 sd n^(-1/5) from a summary (> 1 sample, spread > 0).
double NormalRuleBandwidth(const SampleSummary& summary);

/// InputError prefixed by `who` unless `weights` (when given: non-empty) has `count` entries,
/// all finite and >= 0, with a positive sum.
void CheckSampleWeights(const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Index count,
                        std::string_view who);

/// Weighted standard deviation (reliability weights, unbiased: sum w (x - m)^2 / (V1 - V2 / V1),
/// which is the (n - 1) deviation for equal weights; 0 when V1 = V2 / V1) and Kish's effective
/// count V1^2 / V2, V1 = sum w, V2 = sum w^2. No weights: all 1. The samples must be finite and
/// the weights checked.
struct WeightedMoments {
  double standard_deviation = 0.0;
  double effective_count = 0.0;
};
WeightedMoments ComputeWeightedMoments(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                       const Eigen::Ref<const Eigen::VectorXd>& sample_weights);

/// Weighted sample standard deviation (unbiased for equal weights) and interquartile range.
struct SpreadStatistics {
  double standard_deviation = 0.0;
  double interquartile_range = 0.0;
  double effective_count = 0.0;
};
SpreadStatistics ComputeSpread(const Eigen::Ref<const Eigen::VectorXd>& samples,
                               const Eigen::Ref<const Eigen::VectorXd>& sample_weights);

}  // namespace repmon::monitor
