// Features of a signal (moments, speed-binned means, the Mahalanobis distance) against closed
// forms, and the detectors of the benchmark on a case with a known answer: a pure mean shift of
// Gaussian data, where the difference of the means is the optimal statistic.

#include "repmon/monitor/features.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

#include "repmon/error.hpp"
#include "repmon/monitor/detection.hpp"
#include "repmon/monitor/sample_distance.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::monitor {
namespace {

Eigen::VectorXd Quantiles(Eigen::Index n, bool normal) {
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    x(k) = normal ? NormalQuantile(u) : u;
  }
  return x;
}

TEST(Features, MomentsOfNormalAndUniformQuantiles) {
  const Eigen::VectorXd z = Quantiles(200000, true);
  const SignalMoments m = ComputeMoments(2.0 + 3.0 * z.array());
  EXPECT_NEAR(m.mean, 2.0, 1e-9);
  EXPECT_NEAR(m.standard_deviation, 3.0, 1e-3);
  EXPECT_NEAR(m.rms, std::sqrt(4.0 + 9.0), 1e-3);
  EXPECT_NEAR(m.kurtosis, 3.0, 5e-3);
  // A uniform distribution: kurtosis 9/5.
  EXPECT_NEAR(ComputeMoments(Quantiles(100000, false)).kurtosis, 1.8, 1e-6);
  EXPECT_THROW(ComputeMoments(Eigen::VectorXd::Ones(5)), InputError);
}

TEST(Features, SpeedBinnedMeanOfALinearCurve) {
  // Speeds spread evenly over [-100, 100), value 2 * speed + 1: each bin's mean is the line at
  // the mean speed of its samples; the bins beyond the samples have none.
  const Eigen::VectorXd speed = Eigen::VectorXd::LinSpaced(4000, -100.0, 99.95);
  const Eigen::VectorXd value = 2.0 * speed.array() + 1.0;
  SpeedBins bins;
  bins.speed_min = -100.0;
  bins.speed_max = 140.0;
  bins.bins = 6;  // 40 rad/s wide: the last one (100 to 140) is empty
  const Eigen::VectorXd mean = SpeedBinnedMean(value, speed, bins);
  for (Eigen::Index b = 0; b < 5; ++b) {
    const double lo = -100.0 + 40.0 * static_cast<double>(b);
    const Eigen::ArrayXd in = (speed.array() >= lo && speed.array() < lo + 40.0).cast<double>();
    const double mean_speed = (in * speed.array()).sum() / in.sum();
    EXPECT_NEAR(mean(b), 2.0 * mean_speed + 1.0, 1e-9) << b;
  }
  EXPECT_TRUE(std::isnan(mean(5)));
}

TEST(Features, MahalanobisUnderAKnownCovariance) {
  // (±s1, 0) and (0, ±s2) have covariance diag(2 s1^2 / 3, 2 s2^2 / 3); a third component is
  // NaN in one reference vector and a fourth the same in all: both are left out.
  const double s1 = 2.0, s2 = 0.5, nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::VectorXd> reference = {
      Eigen::Vector4d(s1, 0, 1, 5), Eigen::Vector4d(-s1, 0, nan, 5), Eigen::Vector4d(0, s2, 1, 5),
      Eigen::Vector4d(0, -s2, 1, 5)};
  const MahalanobisDistance distance(reference);
  EXPECT_EQ(distance.Components(), 2);
  const Eigen::VectorXd a = Eigen::Vector4d(1.0, 0.3, 7.0, 1.0);
  const Eigen::VectorXd b = Eigen::Vector4d(-0.5, 0.1, 0.0, 2.0);
  const double expected = std::sqrt(1.5 * 1.5 / (2 * s1 * s1 / 3) + 0.2 * 0.2 / (2 * s2 * s2 / 3));
  EXPECT_NEAR(distance(a, b), expected, 1e-8 * expected);
  EXPECT_EQ(distance(a, a), 0.0);
  EXPECT_THROW(MahalanobisDistance({a}), InputError);
}

// The downdated distances against the brute force: for every pair, the sample covariance of the
// other n - 2 vectors over the varying components, inverted (correlated components of different
// scales; the constant one is left out). MahalanobisDistance itself is not the reference: its
// ridge of 1e-9 on the correlation moves these collinear distances by ~1e-7.
TEST(Features, LeavePairOutMahalanobisMatchesTheCovarianceOfTheOthers) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::VectorXd> vectors;
  for (int j = 0; j < 12; ++j) {
    const double a = normal(rng), b = normal(rng), c = normal(rng);
    vectors.push_back(Eigen::Vector4d(100.0 * a, a + 0.3 * b, 3.0, 0.01 * (c - b)));
  }
  const Eigen::MatrixXd fast = LeavePairOutMahalanobis(vectors);
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    EXPECT_EQ(fast(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)), 0.0);
    for (std::size_t k = 0; k < vectors.size(); ++k) {
      if (k == i) continue;
      const std::vector<Eigen::Index> used = {0, 1, 3};
      Eigen::MatrixXd others(static_cast<Eigen::Index>(vectors.size()) - 2, 3);
      Eigen::Index row = 0;
      for (std::size_t r = 0; r < vectors.size(); ++r) {
        if (r != i && r != k) others.row(row++) = vectors[r](used).transpose();
      }
      const Eigen::MatrixXd centred = others.rowwise() - others.colwise().mean();
      const Eigen::MatrixXd covariance =
          centred.transpose() * centred / static_cast<double>(others.rows() - 1);
      const Eigen::VectorXd delta = vectors[i](used) - vectors[k](used);
      const double brute = std::sqrt(delta.dot(covariance.ldlt().solve(delta)));
      EXPECT_NEAR(fast(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)), brute,
                  1e-10 * brute);
    }
  }
  // Three used components need 7 vectors.
  EXPECT_THROW(
      LeavePairOutMahalanobis(std::vector<Eigen::VectorXd>(vectors.begin(), vectors.begin() + 6)),
      InputError);
}

// Executions of n samples N(0, 1) against N(delta, 1): the sample mean is sufficient for the
// shift, so no detector may beat the difference of the means (beyond sampling noise), and every
// distance must grow with delta as its closed form does.
TEST(Features, ForAMeanShiftTheMeanDifferenceIsTheBestDetector) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int per_class = 40;
  auto auc_of = [&](double delta) {
    std::vector<Eigen::VectorXd> runs;
    for (int j = 0; j < 2 * per_class; ++j) {
      Eigen::VectorXd x(200);
      for (auto& v : x) v = normal(rng) + (j < per_class ? 0.0 : delta);
      runs.push_back(x);
    }
    const std::vector<DensityEstimate> estimates = EstimateOnSharedGrid(runs);
    std::vector<Eigen::VectorXd> sorted;
    for (const auto& x : runs) sorted.push_back(SortedSample(x));
    const std::vector<std::function<double(std::size_t, std::size_t)>> detectors = {
        [&](std::size_t a, std::size_t b) { return std::abs(runs[a].mean() - runs[b].mean()); },
        [&](std::size_t a, std::size_t b) { return Distance(estimates[a], estimates[b]); },
        [&](std::size_t a, std::size_t b) {
          return DistancesOfSorted(sorted[a], sorted[b]).wasserstein;
        },
        [&](std::size_t a, std::size_t b) {
          return DistancesOfSorted(sorted[a], sorted[b]).energy;
        },
        [&](std::size_t a, std::size_t b) {
          return DistancesOfSorted(sorted[a], sorted[b]).kolmogorov_smirnov;
        }};
    std::vector<double> auc;
    for (const auto& d : detectors) {
      const PairDistances pairs = ComputePairDistances(per_class, per_class, d);
      auc.push_back(EvaluateDetection(pairs.same_class, pairs.cross_class).auc);
    }
    return auc;
  };
  const std::vector<double> small = auc_of(0.15), large = auc_of(0.3);
  for (std::size_t k = 1; k < small.size(); ++k) {
    EXPECT_GE(small[0] + 0.01, small[k]) << "detector " << k;
    EXPECT_GE(large[0] + 0.01, large[k]) << "detector " << k;
    EXPECT_GT(large[k], small[k]) << "detector " << k;
  }
}

}  // namespace
}  // namespace repmon::monitor
