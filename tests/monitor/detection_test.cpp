#include "repmon/monitor/detection.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "repmon/monitor/shared_grid.hpp"

namespace repmon::monitor {
namespace {

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

TEST(Detection, NormalQuantileInvertsTheDistributionFunction) {
  for (double p : {1e-10, 0.001, 0.01, 0.3, 0.5, 0.9, 0.99, 1 - 1e-9}) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)) / p, 1.0, 1e-12) << p;
  }
  EXPECT_NEAR(NormalQuantile(0.99), 2.326347874040841, 1e-12);
}

/// P(X <= k) for a Poisson X of mean m, summed term by term.
double PoissonCdf(long k, double m) {
  double term = std::exp(-m), sum = term;
  for (long i = 1; i <= k; ++i) {
    term *= m / static_cast<double>(i);
    sum += term;
  }
  return sum;
}

// The interval's ends are where the Poisson tails hold (1 - confidence)/2, by the distribution
// summed directly; 0 events give -log(tail) in closed form; 5 events at 95 % give the tabulated
// (1.6235, 11.6683).
// R's quantile(c(1, 2, 4, 8), type = 7): 1, 1.75 at 0.25, 3 at 0.5, 8; an infinite value is
// reached, never turned into NaN.
TEST(Detection, SortedQuantileIsRsTypeSevenAndKeepsInfinities) {
  const std::vector<double> v = {1.0, 2.0, 4.0, 8.0};
  EXPECT_EQ(SortedQuantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(SortedQuantile(v, 0.5), 3.0);
  EXPECT_EQ(SortedQuantile(v, 1.0), 8.0);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> open = {-inf, -inf, 1.0, inf, inf};
  EXPECT_EQ(SortedQuantile(open, 0.1), -inf);
  EXPECT_EQ(SortedQuantile(open, 0.5), 1.0);
  EXPECT_EQ(SortedQuantile(open, 0.6), inf);
  EXPECT_EQ(SortedQuantile(open, 0.9), inf);
}

TEST(Detection, PoissonIntervalHoldsItsTailProbabilities) {
  const auto [lo0, hi0] = PoissonMeanInterval(0, 0.95);
  EXPECT_EQ(lo0, 0.0);
  EXPECT_NEAR(hi0, -std::log(0.025), 1e-12);
  for (const long k : {1L, 2L, 5L, 17L, 120L}) {
    for (const double confidence : {0.9, 0.95, 0.99}) {
      const auto [lo, hi] = PoissonMeanInterval(k, confidence);
      const double tail = (1.0 - confidence) / 2.0;
      EXPECT_NEAR(1.0 - PoissonCdf(k - 1, lo), tail, 1e-10) << k << " " << confidence;
      EXPECT_NEAR(PoissonCdf(k, hi), tail, 1e-10) << k << " " << confidence;
      EXPECT_LT(lo, static_cast<double>(k));
      EXPECT_GT(hi, static_cast<double>(k));
    }
  }
  const auto [lo5, hi5] = PoissonMeanInterval(5, 0.95);
  EXPECT_NEAR(lo5, 1.6235, 5e-4);
  EXPECT_NEAR(hi5, 11.6683, 5e-4);
  EXPECT_THROW(PoissonMeanInterval(-1, 0.95), InputError);
  EXPECT_THROW(PoissonMeanInterval(3, 1.0), InputError);
}

TEST(Detection, WilsonIntervalMatchesHandComputation) {
  // 8 of 10 at 95 %: centre (0.8 + 1.92/10) / 1.384, half width 0.2188... (Wilson 1927).
  const auto [lo, hi] = WilsonInterval(8, 10, 0.95);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
}

class GaussianShift : public ::testing::TestWithParam<double> {};

// H0 ~ N(0,1), H1 ~ N(d,1): at Pf = 0.01 the Neyman-Pearson test has Pd = 1 - Phi(z_0.99 - d)
// and the ROC has area Phi(d / sqrt 2).
TEST_P(GaussianShift, PdAndAucMatchTheirClosedForms) {
  const double d = GetParam();
  std::mt19937_64 rng(99 + static_cast<std::uint64_t>(10 * d));
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd h0(400000), h1(40000);
  for (auto& v : h0) v = normal(rng);
  for (auto& v : h1) v = normal(rng) + d;
  const DetectionPerformance perf = EvaluateDetection(h0, h1, {0.01, 0.99, 101});
  const double expected_pd = 1.0 - NormalCdf(NormalQuantile(0.99) - d);
  EXPECT_LE(perf.false_alarm_probability, 0.01);
  EXPECT_NEAR(perf.false_alarm_probability, 0.01, 1e-4);
  EXPECT_GE(expected_pd, perf.pd_lower);
  EXPECT_LE(expected_pd, perf.pd_upper);
  // AUC standard error <= sqrt(AUC (1 - AUC) / min(n0, n1)).
  const double auc = NormalCdf(d / std::sqrt(2.0));
  EXPECT_NEAR(perf.auc, auc, 4.0 * std::sqrt(auc * (1 - auc) / 40000.0) + 1e-4);
  // The ROC runs from (0, 0) to (1, 1) and never falls.
  EXPECT_DOUBLE_EQ(perf.roc_pf(0), 0.0);
  EXPECT_DOUBLE_EQ(perf.roc_pd(perf.roc_pd.size() - 1), 1.0);
  for (Eigen::Index k = 1; k < perf.roc_pd.size(); ++k) {
    EXPECT_GE(perf.roc_pd(k), perf.roc_pd(k - 1));
    EXPECT_GE(perf.roc_pf(k), perf.roc_pf(k - 1));
  }
}

INSTANTIATE_TEST_SUITE_P(Separations, GaussianShift, ::testing::Values(0.5, 1.0, 2.0, 3.0));

TEST(Detection, PairDistancesCountSameAndCrossClassPairs) {
  std::vector<Eigen::VectorXd> sets;
  for (int j = 0; j < 7; ++j) {
    sets.push_back(Eigen::VectorXd::LinSpaced(100, 0.0, 1.0).array() + (j < 3 ? 0.0 : 0.5) +
                   0.01 * j);
  }
  const auto estimates = EstimateOnSharedGrid(sets);
  std::vector<DensityEstimate> c0(estimates.begin(), estimates.begin() + 3);
  std::vector<DensityEstimate> c1(estimates.begin() + 3, estimates.end());
  const PairDistances pairs = ComputePairDistances(c0, c1);
  EXPECT_EQ(pairs.same_class.size(), 3 + 6);
  EXPECT_EQ(pairs.cross_class.size(), 12);
  EXPECT_GT(pairs.cross_class.minCoeff(), pairs.same_class.maxCoeff());
  const DetectionPerformance perf = EvaluateDetection(pairs.same_class, pairs.cross_class);
  EXPECT_DOUBLE_EQ(perf.detection_probability, 1.0);
  EXPECT_DOUBLE_EQ(perf.auc, 1.0);
  // A raised stop flag ends the pairs with Interrupted (as SIGTERM does a study's evaluation);
  // a lowered one changes nothing.
  std::atomic<bool> stop(false);
  EXPECT_EQ(ComputePairDistances(c0, c1, Metric::kHellinger, &stop).cross_class, pairs.cross_class);
  stop = true;
  EXPECT_THROW(ComputePairDistances(c0, c1, Metric::kHellinger, &stop), Interrupted);
}

// The Hellinger pairs share each estimate's square roots; they must be Distance's values to the
// bit: on estimates with negative round-off (clamped), identical estimates (the exact zero), and
// estimates of different widths.
TEST(Detection, HellingerPairsAreDistanceToTheBit) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::VectorXd> sets;
  for (int j = 0; j < 9; ++j) {
    Eigen::VectorXd x(300);
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = (1.0 + 0.2 * j) * normal(random) + 0.1 * j;
    sets.push_back(j == 4 ? sets[1] : x);  // estimate 4 is estimate 1 again
  }
  auto estimates = EstimateOnSharedGrid(sets);
  estimates[2].density(5) = -1e-18;  // round-off below zero
  const std::vector<DensityEstimate> c0(estimates.begin(), estimates.begin() + 4);
  const std::vector<DensityEstimate> c1(estimates.begin() + 4, estimates.end());
  const auto estimate = [&](std::size_t k) -> const DensityEstimate& { return estimates[k]; };
  const PairDistances fast = ComputePairDistances(c0, c1, Metric::kHellinger);
  const PairDistances exact =
      ComputePairDistances(c0.size(), c1.size(), [&](std::size_t a, std::size_t b) {
        return Distance(estimate(a), estimate(b), Metric::kHellinger);
      });
  ASSERT_EQ(fast.same_class.size(), exact.same_class.size());
  ASSERT_EQ(fast.cross_class.size(), exact.cross_class.size());
  for (Eigen::Index k = 0; k < fast.same_class.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(fast.same_class(k)),
              std::bit_cast<std::uint64_t>(exact.same_class(k)))
        << "same-class pair " << k;
  }
  for (Eigen::Index k = 0; k < fast.cross_class.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(fast.cross_class(k)),
              std::bit_cast<std::uint64_t>(exact.cross_class(k)))
        << "cross-class pair " << k;
  }
  EXPECT_EQ(fast.cross_class(5), 0.0);  // estimates 1 and 4 (the first of class 1): identical
  DensityEstimate elsewhere = estimates[0];
  elsewhere.grid.upper += 1.0;
  const std::vector<DensityEstimate> mixed = {estimates[0], elsewhere};
  EXPECT_THROW(ComputePairDistances(mixed, c1, Metric::kHellinger), InputError);
}

// With distance(a, b) = 10 a + b the values name their pairs: the same-class pairs of class 0,
// then of class 1, then every cross pair, each in row order.
TEST(Detection, PairDistancesOfAnyDistanceListThePairsInOrder) {
  const PairDistances pairs = ComputePairDistances(3, 2, [](std::size_t a, std::size_t b) {
    return 10.0 * static_cast<double>(a) + static_cast<double>(b);
  });
  Eigen::VectorXd same(4), cross(6);
  same << 1, 2, 12, 34;
  cross << 3, 4, 13, 14, 23, 24;
  EXPECT_EQ(pairs.same_class, same);
  EXPECT_EQ(pairs.cross_class, cross);
  EXPECT_THROW(ComputePairDistances(1, 2, [](std::size_t, std::size_t) { return 0.0; }),
               repmon::InputError);
}

TEST(Detection, RejectsBadOptions) {
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(10, 0, 1);
  EXPECT_THROW(EvaluateDetection(x, x, {1.0, 0.95, 10}), repmon::InputError);
  EXPECT_THROW(EvaluateDetection(x, Eigen::VectorXd(), {}), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
