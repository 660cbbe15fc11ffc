#include "repmon/monitor/discriminant.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace repmon::monitor {
namespace {

// Two classes of synchronised runs: sample i has mean base_i (+ shift_i in the faulty class) and
// noise sd_i in both. The Fisher weight then converges to shift_i / (2 sd_i^2).
struct Synthetic {
  Eigen::MatrixXd c0, c1;
  Eigen::VectorXd shift, sd;
};

Synthetic MakeClasses(int runs, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Synthetic s;
  s.shift = Eigen::VectorXd::LinSpaced(samples, -1.0, 2.0);
  s.sd = Eigen::VectorXd::LinSpaced(samples, 0.5, 1.5);
  s.c0.resize(runs, samples);
  s.c1.resize(runs, samples);
  for (int r = 0; r < runs; ++r) {
    for (int i = 0; i < samples; ++i) {
      const double base = std::sin(0.1 * i);
      s.c0(r, i) = base + s.sd(i) * normal(rng);
      s.c1(r, i) = base + s.shift(i) + s.sd(i) * normal(rng);
    }
  }
  return s;
}

TEST(Discriminant, ClassStatisticsAreColumnMeansAndPopulationVariances) {
  Eigen::MatrixXd runs(3, 2);
  runs << 1, 10, 2, 20, 6, 30;
  const ClassStatistics s = ComputeClassStatistics(runs);
  EXPECT_DOUBLE_EQ(s.mean(0), 3.0);
  EXPECT_DOUBLE_EQ(s.variance(0), 14.0 / 3.0);  // (4 + 1 + 9) / 3, Eq. 15 divides by M_c
  EXPECT_DOUBLE_EQ(s.variance(1), 200.0 / 3.0);
  EXPECT_THROW(ComputeClassStatistics(runs.topRows(1)), repmon::InputError);
}

TEST(Discriminant, FisherWeightsRecoverTheShiftToVarianceRatio) {
  const Synthetic s = MakeClasses(4000, 40, 17);
  const auto c0 = ComputeClassStatistics(s.c0);
  const auto c1 = ComputeClassStatistics(s.c1);
  const Eigen::VectorXd w = FisherWeights(c0, c1);
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const double expected = s.shift(i) / (2.0 * s.sd(i) * s.sd(i));
    // Sampling error: the mean difference has sd sqrt(2/M) sd_i, the variance sum ~ 2/sqrt(M/2).
    const double tolerance = 5.0 * (std::sqrt(2.0 / 4000.0) / s.sd(i) / 2.0 +
                                    std::abs(expected) * std::sqrt(1.0 / 4000.0));
    EXPECT_NEAR(w(i), expected, tolerance) << "sample " << i;
  }
}

TEST(Discriminant, MeanDifferenceWeightsHaveUnitLengthAndTheShiftsDirection) {
  const Synthetic s = MakeClasses(4000, 40, 23);
  const Eigen::VectorXd w =
      MeanDifferenceWeights(ComputeClassStatistics(s.c0), ComputeClassStatistics(s.c1));
  EXPECT_NEAR(w.norm(), 1.0, 1e-12);
  EXPECT_GT(w.dot(s.shift.normalized()), 0.999);
}

TEST(Discriminant, WorstCaseTakesLargestVarianceAndSmallestDifferencePerBin) {
  ClassStatistics c0, c1;
  c0.mean = Eigen::VectorXd::Zero(6);
  c0.variance = Eigen::VectorXd::Ones(6);
  c1.mean.resize(6);
  c1.mean << 2.0, 0.5, 1.0, -3.0, -1.0, 4.0;
  c1.variance.resize(6);
  c1.variance << 0.0, 2.0, 1.0, 0.5, 0.0, 3.0;
  Eigen::VectorXd speed(6);
  speed << 10, 12, 15, -10, -15, 250;  // bins of width 20 on [-20, 20): [-20,0) and [0,20)
  WorstCaseOptions options{-20.0, 20.0, 2, 1, 1e-12};
  const WorstCaseEnvelope e = ComputeWorstCaseEnvelope(c0, c1, speed, options);
  EXPECT_DOUBLE_EQ(e.bin_center(0), -10.0);
  EXPECT_EQ(e.sample_count(1), 3);  // 250 rad/s is out of range
  EXPECT_DOUBLE_EQ(e.mean_difference(1), 0.5);
  EXPECT_DOUBLE_EQ(e.total_variance(1), 3.0);
  EXPECT_DOUBLE_EQ(e.weight(1), 0.5 / 3.0);
  EXPECT_DOUBLE_EQ(e.mean_difference(0), -1.0);
  EXPECT_DOUBLE_EQ(e.total_variance(0), 1.5);
}

TEST(Discriminant, SparseBinsAreReportedEmpty) {
  ClassStatistics c0{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), 2};
  ClassStatistics c1{Eigen::VectorXd::Ones(3), Eigen::VectorXd::Ones(3), 2};
  Eigen::VectorXd speed(3);
  speed << 1.0, 2.0, 3.0;
  WorstCaseOptions options{0.0, 10.0, 1, 5, 1e-12};
  const WorstCaseEnvelope e = ComputeWorstCaseEnvelope(c0, c1, speed, options);
  EXPECT_TRUE(std::isnan(e.weight(0)));
}

}  // namespace
}  // namespace repmon::monitor
