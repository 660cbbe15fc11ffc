#include "repmon/monitor/cusum.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace repmon::monitor {
namespace {

TEST(Cusum, HandComputedSequenceWithResetAtZero) {
  Eigen::VectorXd s(6);
  s << 0.5, 0.1, 0.0, 0.9, 1.2, 0.2;
  // nu = 0.3: g = 0.2, 0 (reset), 0, 0.6, 1.5, 1.4
  const CusumResult r = RunCusum(s, 0.3, CusumOptions{1.0, false});
  Eigen::VectorXd expected(6);
  expected << 0.2, 0.0, 0.0, 0.6, 1.5, 1.4;
  for (Eigen::Index j = 0; j < 6; ++j) EXPECT_NEAR(r.statistic(j), expected(j), 1e-15);
  ASSERT_TRUE(r.first_alarm.has_value());
  EXPECT_EQ(*r.first_alarm, 4);
  EXPECT_EQ(r.alarm_count, 2);
  EXPECT_FALSE(r.alarm(3));
}

TEST(Cusum, ResetAfterAlarmRestartsFromZero) {
  Eigen::VectorXd s(3);
  s << 2.0, 2.0, 0.0;
  const CusumResult r = RunCusum(s, 0.5, CusumOptions{1.0, true});
  EXPECT_DOUBLE_EQ(r.statistic(0), 1.5);
  EXPECT_DOUBLE_EQ(r.statistic(1), 1.5);  // restarted from 0 after the first alarm
  EXPECT_EQ(r.alarm_count, 2);
}

TEST(Cusum, DriftIsMeanPlusKappaSigmaOfTheNominalIncrements) {
  Eigen::VectorXd s(6);
  s << 1.0, 2.0, 3.0, 4.0, 100.0, 100.0;
  const Drift d = DriftFromNominal(s, 4, 3.0);
  EXPECT_DOUBLE_EQ(d.mean, 2.5);
  EXPECT_NEAR(d.standard_deviation, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(d.Value(), 2.5 + 3.0 * std::sqrt(5.0 / 3.0), 1e-14);
  EXPECT_THROW(DriftFromNominal(s, 1, 3.0), repmon::InputError);
  EXPECT_THROW(DriftFromNominal(s, 7, 3.0), repmon::InputError);
}

TEST(Cusum, PerStepDriftMatchesPiecewiseConstantRuns) {
  Eigen::VectorXd s(4);
  s << 1.0, 1.0, 1.0, 1.0;
  Eigen::VectorXd nu(4);
  nu << 0.5, 2.0, 0.25, 0.25;
  const CusumResult r = RunCusum(s, nu);
  EXPECT_DOUBLE_EQ(r.statistic(0), 0.5);
  EXPECT_DOUBLE_EQ(r.statistic(1), 0.0);
  EXPECT_DOUBLE_EQ(r.statistic(2), 0.75);
  EXPECT_DOUBLE_EQ(r.statistic(3), 1.5);
  EXPECT_THROW(RunCusum(s, Eigen::VectorXd::Zero(3)), repmon::InputError);
}

TEST(Cusum, RejectsNonFiniteInput) {
  Eigen::VectorXd s(2);
  s << 1.0, NAN;
  EXPECT_THROW(RunCusum(s, 0.1), repmon::InputError);
}

// For i.i.d. N(0,1) increments, drift k = 0.5 and threshold h = 4 the in-control average run
// length is 336 (e.g. Montgomery, Introduction to Statistical Quality Control, Table 9.3;
// Hawkins and Olwell 1998 give 336.4).
constexpr double kPublishedArl = 336.0;

TEST(Cusum, MonteCarloRunLengthMatchesThePublishedValue) {
  std::mt19937_64 rng(2012);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int runs = 20000;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int run = 0; run < runs; ++run) {
    double g = 0.0;
    int length = 0;
    do {
      g = std::max(0.0, g + normal(rng) - 0.5);
      ++length;
    } while (g <= 4.0);
    sum += length;
    sum_sq += static_cast<double>(length) * length;
  }
  const double mean = sum / runs;
  const double standard_error = std::sqrt((sum_sq / runs - mean * mean) / runs);
  EXPECT_NEAR(mean, kPublishedArl, 3.0 * standard_error + 0.5);
}

TEST(Cusum, MarkovChainRunLengthMatchesThePublishedValue) {
  EXPECT_NEAR(GaussianCusumAverageRunLength(0.0, 1.0, 0.5, 4.0), kPublishedArl, 1.5);
  // A scale change of data, drift and threshold leaves the run length unchanged.
  EXPECT_NEAR(GaussianCusumAverageRunLength(0.02, 0.01, 0.025, 0.04),
              GaussianCusumAverageRunLength(2.0, 1.0, 2.5, 4.0), 1e-6);
}

TEST(Cusum, ThresholdForRunLengthInvertsTheRunLength) {
  const double h = ThresholdForAverageRunLength(0.0, 1.0, 0.5, kPublishedArl);
  EXPECT_NEAR(h, 4.0, 0.02);
}

}  // namespace
}  // namespace repmon::monitor
