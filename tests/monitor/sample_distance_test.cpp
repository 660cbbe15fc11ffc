// Distances between samples: the closed forms for shifted normals, hand-computed small cases with
// ties, and the energy distance against its definition by all pairs.

#include "repmon/monitor/sample_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "repmon/error.hpp"
#include "repmon/monitor/detection.hpp"

namespace repmon::monitor {
namespace {

double Phi(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

// The n quantiles Phi^-1((k + 1/2) / n): a sample whose empirical distribution is the standard
// normal's to within 1/n, without sampling noise.
Eigen::VectorXd NormalQuantiles(Eigen::Index n) {
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    x(k) = NormalQuantile((static_cast<double>(k) + 0.5) / static_cast<double>(n));
  }
  return x;
}

// For N(0, 1) against N(d, 1): W1 = d; KS = 2 Phi(d/2) - 1; the energy distance squared is
// 2 E|X - Y| - E|X - X'| - E|Y - Y'| with X - Y ~ N(-d, 2) and E|N(mu, s^2)| =
// s sqrt(2/pi) exp(-mu^2 / (2 s^2)) + mu (1 - 2 Phi(-mu / s)).
TEST(SampleDistance, ShiftedNormalsMatchTheClosedForms) {
  const Eigen::Index n = 100000;
  const Eigen::VectorXd a = NormalQuantiles(n);
  for (const double d : {0.1, 0.5, 1.0, 3.0}) {
    const Eigen::VectorXd b = a.array() + d;
    const SampleDistances s = SampleDistancesOf(a, b);
    // Shifting any sample by d moves its distribution function by d: W1 is d exactly.
    EXPECT_NEAR(s.wasserstein, d, 1e-12 * std::max(1.0, d)) << d;
    EXPECT_NEAR(s.kolmogorov_smirnov, 2.0 * Phi(d / 2.0) - 1.0, 2.0 / static_cast<double>(n)) << d;
    const double e_xy = 2.0 / std::sqrt(std::numbers::pi) * std::exp(-d * d / 4.0) +
                        d * (1.0 - 2.0 * Phi(-d / std::numbers::sqrt2));
    const double e_xx = 2.0 / std::sqrt(std::numbers::pi);
    EXPECT_NEAR(s.energy, std::sqrt(2.0 * e_xy - 2.0 * e_xx), 1e-4) << d;
  }
}

TEST(SampleDistance, SmallCasesByHandWithTies) {
  const SampleDistances one =
      SampleDistancesOf(Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_DOUBLE_EQ(one.wasserstein, 1.0);
  EXPECT_DOUBLE_EQ(one.kolmogorov_smirnov, 1.0);
  EXPECT_DOUBLE_EQ(one.energy, std::sqrt(2.0));  // 2 E|X - Y| = 2, the others 0
  // F_a = 2/3 and F_b = 1/3 on [0, 1): every distance reads the gap 1/3 over a unit length.
  Eigen::VectorXd a(3), b(3);
  a << 1, 0, 0;
  b << 0, 1, 1;
  const SampleDistances tied = SampleDistancesOf(a, b);
  EXPECT_DOUBLE_EQ(tied.wasserstein, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(tied.kolmogorov_smirnov, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(tied.energy, std::sqrt(2.0 / 9.0));
  const SampleDistances same = SampleDistancesOf(a, a);
  EXPECT_EQ(same.wasserstein, 0.0);
  EXPECT_EQ(same.kolmogorov_smirnov, 0.0);
  EXPECT_EQ(same.energy, 0.0);
  EXPECT_THROW(SampleDistancesOf(Eigen::VectorXd(), a), InputError);
  Eigen::VectorXd nan = a;
  nan(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SampleDistancesOf(nan, a), InputError);
}

// The energy distance by its definition over all pairs (means over all n^2 pairs, the empirical
// distributions' expectations) against the one pass over the distribution functions; and W1
// against the mean gap of the sorted samples, which it equals for samples of one size.
TEST(SampleDistance, AgreesWithTheDefinitionsByAllPairs) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd a(300), b(200), c(300);
  for (auto& v : a) v = normal(rng);
  for (auto& v : b) v = 0.4 + 1.5 * normal(rng);
  for (auto& v : c) v = std::round(4.0 * normal(rng)) / 4.0;  // many ties
  auto mean_gap = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    double sum = 0.0;
    for (double u : x) sum += (y.array() - u).abs().sum();
    return sum / static_cast<double>(x.size() * y.size());
  };
  for (const Eigen::VectorXd* other : {&b, &c}) {
    const double definition =
        std::sqrt(2.0 * mean_gap(a, *other) - mean_gap(a, a) - mean_gap(*other, *other));
    EXPECT_NEAR(SampleDistancesOf(a, *other).energy, definition, 1e-12);
  }
  const Eigen::VectorXd sa = SortedSample(a), sc = SortedSample(c);
  EXPECT_NEAR(DistancesOfSorted(sa, sc).wasserstein, (sa - sc).cwiseAbs().mean(), 1e-12);
}

}  // namespace
}  // namespace repmon::monitor
