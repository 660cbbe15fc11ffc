// The commissioning diagnostics: Mann-Kendall against its closed form on a monotone sequence,
// its size on i.i.d. data (p-values uniform), the tie correction, the lag-1 autocorrelation of
// sequences whose value is known, and Sen's slope with its interval against every pairwise slope
// sorted, on a line, and in its coverage of a known slope.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/monitor/commissioning_diagnostics.hpp"
#include "repmon/monitor/detection.hpp"

namespace repmon::monitor {
namespace {

TEST(CommissioningDiagnostics, MonotoneSequenceHasTheClosedFormTest) {
  Eigen::VectorXd x(10);
  for (int i = 0; i < 10; ++i) x(i) = std::exp(0.3 * i);
  const CommissioningDiagnostics d = DiagnoseCommissioning(x);
  // S = 45 of 45 pairs; Var S = 10 * 9 * 25 / 18 = 125; z = (45 - 1) / sqrt(125).
  EXPECT_DOUBLE_EQ(d.trend_tau, 1.0);
  EXPECT_NEAR(d.trend_p_value, std::erfc(44.0 / std::sqrt(125.0) / std::sqrt(2.0)), 1e-15);
  EXPECT_TRUE(d.Trends());
  EXPECT_FALSE(d.Warning("the statistic").empty());
  const CommissioningDiagnostics down = DiagnoseCommissioning(-x);
  EXPECT_DOUBLE_EQ(down.trend_tau, -1.0);
  EXPECT_DOUBLE_EQ(down.trend_p_value, d.trend_p_value);
}

TEST(CommissioningDiagnostics, TiesReduceTheVariance) {
  // 1 1 2 2 3 3 3 4: S counts the 20 untied increasing pairs of the 28 less 5 tied ones (= 23),
  // Var S = (8*7*21 - 2*(2*1*9) - 3*2*11) / 18 = (1176 - 36 - 66) / 18.
  Eigen::VectorXd x(8);
  x << 1, 1, 2, 2, 3, 3, 3, 4;
  const CommissioningDiagnostics d = DiagnoseCommissioning(x);
  const double variance = (1176.0 - 36.0 - 66.0) / 18.0;
  EXPECT_NEAR(d.trend_p_value, std::erfc((23.0 - 1.0) / std::sqrt(variance) / std::sqrt(2.0)),
              1e-15);
  EXPECT_NEAR(d.trend_tau, 23.0 / std::sqrt(28.0 * (28.0 - 5.0)), 1e-15);
}

TEST(CommissioningDiagnostics, IidSequencesRejectAtTheirLevel) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal;
  int rejected = 0;
  constexpr int kSequences = 2000;
  for (int s = 0; s < kSequences; ++s) {
    Eigen::VectorXd x(60);
    for (auto& v : x) v = normal(random);
    rejected += DiagnoseCommissioning(x).trend_p_value < 0.05;
  }
  // 5 % of them, within 3 binomial standard errors.
  EXPECT_NEAR(rejected / double(kSequences), 0.05, 3.0 * std::sqrt(0.05 * 0.95 / kSequences));
}

TEST(CommissioningDiagnostics, LagOneAutocorrelationOfKnownSequences) {
  Eigen::VectorXd alternating(20);
  for (int i = 0; i < 20; ++i) alternating(i) = i % 2 == 0 ? 1.0 : -1.0;
  // sum of 19 products of -1 over a total of 20.
  EXPECT_DOUBLE_EQ(DiagnoseCommissioning(alternating).lag1_autocorrelation, -19.0 / 20.0);
  // Consecutive distances |X_(j-1) - X_j| of i.i.d. normals: positively dependent.
  std::mt19937_64 random(4);
  std::normal_distribution<double> normal;
  Eigen::VectorXd d(20000);
  double last = normal(random);
  for (auto& v : d) {
    const double next = normal(random);
    v = std::abs(next - last);
    last = next;
  }
  const double r1 = DiagnoseCommissioning(d).lag1_autocorrelation;
  EXPECT_GT(r1, 0.1);
  EXPECT_LT(r1, 0.3);
  EXPECT_THROW(DiagnoseCommissioning(Eigen::VectorXd::Ones(5)), InputError);
  EXPECT_TRUE(std::isnan(DiagnoseCommissioning(Eigen::VectorXd::Ones(9)).lag1_autocorrelation));
}

// The slope of fractional rank r (1-based) among all pairwise slopes, sorted: the definition the
// bisection must meet without forming them.
double SortedSlopeOfRank(const Eigen::VectorXd& x, double rank) {
  std::vector<double> slopes;
  for (Eigen::Index j = 1; j < x.size(); ++j) {
    for (Eigen::Index i = 0; i < j; ++i) slopes.push_back((x(j) - x(i)) / double(j - i));
  }
  std::sort(slopes.begin(), slopes.end());
  rank = std::clamp(rank, 1.0, double(slopes.size()));
  const auto below = static_cast<std::size_t>(std::floor(rank)) - 1;
  if (rank == std::floor(rank)) return slopes[below];
  return slopes[below] + (rank - std::floor(rank)) * (slopes[below + 1] - slopes[below]);
}

TEST(CommissioningDiagnostics, SenSlopeAndItsIntervalAreThoseOfTheSortedSlopes) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal;
  for (const int n : {8, 9, 30, 61, 200}) {
    for (const bool rounded : {false, true}) {  // rounded: many ties in value
      Eigen::VectorXd x(n);
      for (int k = 0; k < n; ++k) {
        const double v = 0.02 * k + normal(random);
        x(k) = rounded ? std::round(2.0 * v) : v;
      }
      const CommissioningDiagnostics d = DiagnoseCommissioning(x);
      const double pairs = 0.5 * n * (n - 1.0);
      // Var S as in TiesReduceTheVariance, recomputed here from the counts of tied values.
      std::vector<double> sorted(x.data(), x.data() + n);
      std::sort(sorted.begin(), sorted.end());
      double variance = n * (n - 1.0) * (2.0 * n + 5.0);
      for (std::size_t i = 0; i < sorted.size();) {
        std::size_t j = i;
        while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
        const double t = double(j - i);
        variance -= t * (t - 1.0) * (2.0 * t + 5.0);
        i = j;
      }
      const double c = NormalQuantile(1.0 - 0.5 * kTrendSignificance) * std::sqrt(variance / 18.0);
      const double tolerance = 1e-12 * (x.maxCoeff() - x.minCoeff());
      EXPECT_NEAR(d.trend_slope, SortedSlopeOfRank(x, 0.5 * (pairs + 1.0)), tolerance) << n;
      // R trend::sens.slope: rank.lo = round((k - C) / 2), rank.up = round((k + C) / 2 + 1).
      EXPECT_NEAR(d.trend_slope_low, SortedSlopeOfRank(x, std::nearbyint(0.5 * (pairs - c))),
                  tolerance)
          << n;
      EXPECT_NEAR(d.trend_slope_high, SortedSlopeOfRank(x, std::nearbyint(0.5 * (pairs + c) + 1.0)),
                  tolerance)
          << n;
      EXPECT_LE(d.trend_slope_low, d.trend_slope);
      EXPECT_LE(d.trend_slope, d.trend_slope_high);
    }
  }
}

TEST(CommissioningDiagnostics, SenSlopeOfALineIsItsSlope) {
  Eigen::VectorXd x(40);
  for (int k = 0; k < 40; ++k) x(k) = 3.0 - 0.25 * k;
  const CommissioningDiagnostics d = DiagnoseCommissioning(x);
  EXPECT_NEAR(d.trend_slope, -0.25, 1e-14);
  EXPECT_NEAR(d.trend_slope_low, -0.25, 1e-14);
  EXPECT_NEAR(d.trend_slope_high, -0.25, 1e-14);
  const CommissioningDiagnostics flat = DiagnoseCommissioning(Eigen::VectorXd::Constant(12, 2.0));
  EXPECT_EQ(flat.trend_slope_high, 0.0);
  EXPECT_FALSE(flat.RulesOutTrendOver(100.0, 0.0));  // no margin: nothing is ruled out
  EXPECT_TRUE(flat.RulesOutTrendOver(100.0, 1e-9));
}

// Under i.i.d. noise about a line the interval holds the line's slope with probability
// 1 - kTrendSignificance (distribution-free, up to the normal approximation of S); a level
// statistic's horizon check then passes exactly when the upper end times the horizon stays
// below the margin.
TEST(CommissioningDiagnostics, SenIntervalCoversAKnownSlopeAtItsLevel) {
  std::mt19937_64 random(6);
  std::exponential_distribution<double> skewed(1.0);  // distances are skewed, not normal
  constexpr int kSequences = 4000;
  constexpr double kSlope = 0.01;
  int covered = 0;
  for (int s = 0; s < kSequences; ++s) {
    Eigen::VectorXd x(60);
    for (int k = 0; k < 60; ++k) x(k) = kSlope * k + skewed(random);
    const CommissioningDiagnostics d = DiagnoseCommissioning(x);
    covered += d.trend_slope_low <= kSlope && kSlope <= d.trend_slope_high;
    const double horizon = 200.0, slack = 1.0;
    EXPECT_EQ(d.RulesOutTrendOver(horizon, slack), d.trend_slope_high * horizon < slack);
  }
  const double p = 1.0 - kTrendSignificance;
  EXPECT_NEAR(covered / double(kSequences), p, 3.0 * std::sqrt(p * (1.0 - p) / kSequences));
}

}  // namespace
}  // namespace repmon::monitor
