// The commissioning diagnostics: Mann-Kendall against its closed form on a monotone sequence,
// its size on i.i.d. data (p-values uniform), the tie correction, and the lag-1 autocorrelation of
// sequences whose value is known.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "repmon/error.hpp"
#include "repmon/monitor/commissioning_diagnostics.hpp"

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

}  // namespace
}  // namespace repmon::monitor
