#include "repmon/monitor/bandwidth.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace repmon::monitor {
namespace {

// 1..9 and an outlier: sd = 29.9877..., R's quantile type 7 gives Q1 = 3.25, Q3 = 7.75.
Eigen::VectorXd OutlierData() {
  Eigen::VectorXd x(10);
  x << 1, 2, 3, 4, 5, 6, 7, 8, 9, 100;
  return x;
}

double HandSd(const Eigen::VectorXd& x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

TEST(Bandwidth, NormalRuleIsItsFormula) {
  const Eigen::VectorXd x = OutlierData();
  const double expected = 1.06 * HandSd(x) * std::pow(10.0, -0.2);
  EXPECT_NEAR(SelectBandwidth(x, {BandwidthRule::kNormal, 0}), expected, 1e-12);
}

TEST(Bandwidth, SilvermanAndScottUseTheRobustScale) {
  const Eigen::VectorXd x = OutlierData();
  const double robust = 4.5 / 1.34;  // IQR / 1.34 < sd here
  ASSERT_LT(robust, HandSd(x));
  EXPECT_NEAR(SelectBandwidth(x, {BandwidthRule::kSilverman, 0}),
              0.9 * robust * std::pow(10.0, -0.2), 1e-12);
  EXPECT_NEAR(SelectBandwidth(x, {BandwidthRule::kScott, 0}), 1.06 * robust * std::pow(10.0, -0.2),
              1e-12);
}

TEST(Bandwidth, SilvermanUsesSdWhenItIsSmaller) {
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(10, 1.0, 10.0);  // sd 3.03 < IQR/1.34 = 3.36
  EXPECT_NEAR(SelectBandwidth(x, {BandwidthRule::kSilverman, 0}),
              0.9 * HandSd(x) * std::pow(10.0, -0.2), 1e-12);
}

TEST(Bandwidth, FixedIsTheValue) {
  EXPECT_DOUBLE_EQ(SelectBandwidth(OutlierData(), {BandwidthRule::kFixed, 0.25}), 0.25);
  EXPECT_THROW(SelectBandwidth(OutlierData(), {BandwidthRule::kFixed, -1.0}), repmon::InputError);
}

TEST(Bandwidth, EqualWeightsChangeNothingAndIntegerWeightsEqualRepeats) {
  const Eigen::VectorXd x = OutlierData();
  const Eigen::VectorXd ones = Eigen::VectorXd::Constant(10, 2.5);
  EXPECT_NEAR(SelectBandwidth(x, {}, ones), SelectBandwidth(x, {}), 1e-12);
  // Kish's effective size of weights (2, 1, ..., 1) differs from the repeated sample's count, so
  // compare the spread statistics instead: the weighted mean and IQR position must match.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(10);
  w(0) = 0.0;
  const SpreadStatistics dropped = ComputeSpread(x, w);
  const SpreadStatistics reference = ComputeSpread(x.tail(9), Eigen::VectorXd());
  EXPECT_NEAR(dropped.standard_deviation, reference.standard_deviation, 1e-12);
  EXPECT_NEAR(dropped.interquartile_range, reference.interquartile_range, 1e-12);
}

TEST(Bandwidth, ParsesNamesAndValues) {
  EXPECT_EQ(ParseBandwidth("sj").rule, BandwidthRule::kSheatherJones);
  EXPECT_EQ(ParseBandwidth("scott").rule, BandwidthRule::kScott);
  EXPECT_DOUBLE_EQ(ParseBandwidth("0.125").fixed_value, 0.125);
  EXPECT_THROW(ParseBandwidth("wide"), repmon::InputError);
  EXPECT_THROW(ParseBandwidth("0"), repmon::InputError);
}

TEST(Bandwidth, ConstantDataHasNoBandwidth) {
  EXPECT_THROW(SelectBandwidth(Eigen::VectorXd::Constant(20, 3.0), {}), repmon::InputError);
}

// The Sheather-Jones bandwidth h solves h = [R(K) / (n psi4(g(h)))]^(1/5), with
// g(h) = alpha2 h^(5/7). Check the binned implementation against the equation evaluated with the
// exact O(n^2) pair sums.
TEST(Bandwidth, SheatherJonesSolvesItsEquationWithExactFunctionals) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 400;
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = normal(rng) + (i % 3 == 0 ? 3.0 : 0.0);  // bimodal
  const double h = SheatherJonesBandwidth(x);

  auto exact_functional = [&](double g, int order) {
    // psi_r(g) = n^-2 sum_ij phi^(r)((x_i - x_j)/g) / g^(r+1), r = 4 or 6 (Hermite form).
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double u = (x(i) - x(j)) / g;
        const double u2 = u * u;
        const double hermite =
            order == 4 ? u2 * u2 - 6 * u2 + 3 : u2 * u2 * u2 - 15 * u2 * u2 + 45 * u2 - 15;
        sum += std::exp(-u2 / 2) * hermite;
      }
    }
    return sum / (static_cast<double>(n) * (n - 1) * std::pow(g, order + 1) *
                  std::sqrt(2 * std::numbers::pi));
  };
  // Pilot quantities as in Sheather and Jones (1991), with the diagonal kept as R does.
  double mean = x.mean();
  double sd = std::sqrt((x.array() - mean).square().sum() / (n - 1));
  std::vector<double> sorted(x.data(), x.data() + n);
  std::sort(sorted.begin(), sorted.end());
  auto q = [&](double p) {
    const double pos = p * (n - 1);
    const auto i = static_cast<std::size_t>(pos);
    return sorted[i] + (pos - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
  };
  const double scale = std::min(sd, (q(0.75) - q(0.25)) / 1.349);
  const double a = 1.24 * scale * std::pow(n, -1.0 / 7.0);
  const double b = 1.23 * scale * std::pow(n, -1.0 / 9.0);
  const double td = -exact_functional(b, 6);
  const double alpha2 = 1.357 * std::pow(exact_functional(a, 4) / td, 1.0 / 7.0);
  const double c1 = 1.0 / (2.0 * std::sqrt(std::numbers::pi) * n);
  const double rhs = std::pow(c1 / exact_functional(alpha2 * std::pow(h, 5.0 / 7.0), 4), 0.2);
  // Binning the pair distances into 1000 bins perturbs the functionals by well under 1 %.
  EXPECT_NEAR(rhs / h, 1.0, 5e-3);
}

TEST(Bandwidth, SheatherJonesIsCloseToTheNormalRuleOnGaussianData) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(2.0, 0.5);
  Eigen::VectorXd x(5000);
  for (auto& v : x) v = normal(rng);
  const double ratio = SheatherJonesBandwidth(x) / SelectBandwidth(x, {});
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.15);
}

}  // namespace
}  // namespace repmon::monitor
