#include "repmon/monitor/cusum.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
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
  s << 1.0, std::numeric_limits<double>::quiet_NaN();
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

namespace repmon::monitor {
namespace {

// The in-control run length of a CUSUM with drift nu and threshold h, measured by Monte Carlo
// on fresh increments from `draw`.
template <typename Draw>
double MeasuredRunLength(Draw draw, double nu, double h, int runs) {
  double total = 0.0;
  for (int r = 0; r < runs; ++r) {
    double g = 0.0;
    long steps = 0;
    while (g <= h) {
      g = std::max(0.0, g + draw() - nu);
      ++steps;
    }
    total += static_cast<double>(steps);
  }
  return total / runs;
}

// Skewed, positive increments like Hellinger's: the empirical design meets the target within
// 15 %; the Gaussian one, fitted to the same increments, misses by more.
template <typename Law>
void ExpectEmpiricalDesignMeetsTarget(Law law, const char* name) {
  std::mt19937_64 random(2024);
  Eigen::VectorXd nominal(2000);
  for (auto& s : nominal) s = law(random);
  const double mean = nominal.mean();
  const double sd = std::sqrt((nominal.array() - mean).square().sum() /
                              (static_cast<double>(nominal.size()) - 1.0));
  const double nu = mean + 0.5 * sd;  // a small kappa, so that the run lengths stay testable
  const double target = 200.0;
  const double empirical = DesignThreshold(nominal, nu, target, ArlMethod::kEmpirical);
  const double gaussian = DesignThreshold(nominal, nu, target, ArlMethod::kGaussian);
  const auto draw = [&] { return law(random); };
  const double measured_empirical = MeasuredRunLength(draw, nu, empirical, 3000);
  const double measured_gaussian = MeasuredRunLength(draw, nu, gaussian, 3000);
  EXPECT_NEAR(measured_empirical, target, 0.15 * target) << name;
  EXPECT_GT(std::abs(measured_gaussian - target), std::abs(measured_empirical - target))
      << name << ": gaussian design runs " << measured_gaussian << ", empirical "
      << measured_empirical;
  std::cout << name << ": target " << target << ", empirical design h = " << empirical << " runs "
            << measured_empirical << ", gaussian h = " << gaussian << " runs " << measured_gaussian
            << "\n";
}

TEST(ThresholdDesign, EmpiricalMeetsTheTargetOnGammaIncrements) {
  std::gamma_distribution<double> gamma(1.5, 0.004);
  ExpectEmpiricalDesignMeetsTarget([&](std::mt19937_64& r) { return gamma(r); }, "gamma(1.5)");
}

TEST(ThresholdDesign, EmpiricalMeetsTheTargetOnLogNormalIncrements) {
  std::lognormal_distribution<double> lognormal(-5.0, 0.8);
  ExpectEmpiricalDesignMeetsTarget([&](std::mt19937_64& r) { return lognormal(r); },
                                   "lognormal(0.8)");
}

// On Gaussian increments the two designs agree.
TEST(ThresholdDesign, EmpiricalMatchesGaussianOnGaussianIncrements) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.01, 0.003);
  Eigen::VectorXd nominal(4000);
  for (auto& s : nominal) s = normal(random);
  const double nu = nominal.mean() + 0.5 * 0.003;
  const double empirical = DesignThreshold(nominal, nu, 300.0, ArlMethod::kEmpirical);
  const double gaussian = DesignThreshold(nominal, nu, 300.0, ArlMethod::kGaussian);
  EXPECT_NEAR(empirical, gaussian, 0.05 * gaussian);
}

TEST(ThresholdDesign, RefusesTooFewOrConstantIncrements) {
  EXPECT_THROW(DesignThreshold(Eigen::VectorXd::Constant(1, 0.1), 0.1, 100, ArlMethod::kEmpirical),
               InputError);
  EXPECT_THROW(DesignThreshold(Eigen::VectorXd::Constant(5, 0.1), 0.2, 100, ArlMethod::kGaussian),
               InputError);
  EXPECT_EQ(ParseArlMethod("empirical"), ArlMethod::kEmpirical);
  EXPECT_THROW(ParseArlMethod("bootstrap"), InputError);
}

}  // namespace
}  // namespace repmon::monitor

namespace repmon::monitor {
namespace {

// The gamma chain against a Monte Carlo run length on gamma increments, and the exponential case
// (shape 1) of its CDF.
TEST(ThresholdDesign, GammaDesignMeetsTheTargetOnGammaIncrements) {
  std::mt19937_64 random(77);
  std::gamma_distribution<double> gamma(2.0, 0.003);
  Eigen::VectorXd nominal(3000);
  for (auto& s : nominal) s = gamma(random);
  const double mean = nominal.mean();
  const double sd = std::sqrt((nominal.array() - mean).square().sum() /
                              (static_cast<double>(nominal.size()) - 1.0));
  const double nu = mean + sd;
  const double h = DesignThreshold(nominal, nu, 300.0, ArlMethod::kGamma);
  double total = 0.0;
  constexpr int kRuns = 3000;
  for (int r = 0; r < kRuns; ++r) {
    double g = 0.0;
    long steps = 0;
    while (g <= h) g = std::max(0.0, g + gamma(random) - nu), ++steps;
    total += static_cast<double>(steps);
  }
  EXPECT_NEAR(total / kRuns, 300.0, 0.15 * 300.0);
}

// A coarser chain is a coarser quadrature of the same run length: its threshold converges to the
// fine chain's as the states grow (the differences shrink), and the default is the 400 states.
TEST(ThresholdDesign, CoarserChainsConvergeToTheDefault) {
  std::mt19937_64 random(5);
  std::gamma_distribution<double> gamma(3.0, 0.01);
  Eigen::VectorXd nominal(200);
  for (auto& s : nominal) s = gamma(random);
  const double nu = nominal.mean() + 0.01;
  const double fine = DesignThreshold(nominal, nu, 500.0, ArlMethod::kGamma);
  EXPECT_EQ(DesignThreshold(nominal, nu, 500.0, ArlMethod::kGamma, kDefaultChainStates), fine);
  double previous = std::numeric_limits<double>::infinity();
  for (const int states : {50, 100, 200}) {
    const double error =
        std::abs(DesignThreshold(nominal, nu, 500.0, ArlMethod::kGamma, states) - fine);
    EXPECT_LT(error, previous) << states;
    EXPECT_LT(error, 0.02 * fine) << states;
    previous = error;
  }
  EXPECT_THROW(DesignThreshold(nominal, nu, 500.0, ArlMethod::kGamma, 1), InputError);
}

TEST(ThresholdDesign, GammaChainWithShapeOneIsTheExponentialOne) {
  // Exponential increments (mean = sd = 1): P(X <= x) = 1 - exp(-(x + nu)); the two chains agree
  // when the empirical one is given a large exponential sample.
  std::mt19937_64 random(9);
  std::exponential_distribution<double> exponential(1.0);
  Eigen::VectorXd sample(20000);
  for (auto& s : sample) s = exponential(random);
  const double gamma = GammaCusumAverageRunLength(1.0, 1.0, 1.5, 2.0);
  const double empirical = EmpiricalCusumAverageRunLength(sample, 1.5, 2.0);
  EXPECT_NEAR(empirical, gamma, 0.05 * gamma);
}

TEST(ThresholdDesign, ATargetBelowTheShortestRunLengthIsRefused) {
  Eigen::VectorXd nominal(5);
  nominal << 0.010, 0.012, 0.011, 0.013, 0.009;
  const double nu = nominal.mean() + 3.0 * 0.0016;
  EXPECT_THROW(DesignThreshold(nominal, nu, 5.0, ArlMethod::kGaussian), InputError);
  // With kappa = 7 the shortest run length is near 1e12, with kappa = 30 the
  // chain is singular; the messages still say what happened.
  for (const auto& [kappa, fragment] : {std::pair{7.0, "e+"}, {30.0, "practically forever"}}) {
    try {
      DesignThreshold(nominal, nominal.mean() + kappa * 0.0016, 1e6, ArlMethod::kGaussian);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace repmon::monitor

namespace repmon::monitor {
namespace {

// Two tasks whose increments follow different gamma laws, each CUSUM step against its own
// task's drift, the task of each step drawn at random (30 % / 70 %): the threshold designed for
// the mixture meets its run length by Monte Carlo.
TEST(ThresholdDesign, MixtureDesignMeetsTheTargetWhenTasksInterleave) {
  std::mt19937_64 random(123);
  std::gamma_distribution<double> first_law(2.0, 0.003), second_law(4.0, 0.005);
  std::vector<IncrementSource> sources(2);
  sources[0].nominal.resize(3000);
  sources[1].nominal.resize(3000);
  for (auto& s : sources[0].nominal) s = first_law(random);
  for (auto& s : sources[1].nominal) s = second_law(random);
  for (IncrementSource& source : sources) {
    const Drift drift = DriftFromNominal(source.nominal, source.nominal.size(), 1.0);
    source.drift = drift.Value();
  }
  sources[0].share = 0.3;
  sources[1].share = 0.7;
  const double h = DesignThreshold(sources, 300.0, ArlMethod::kGamma);
  std::bernoulli_distribution second_task(0.7);
  double total = 0.0;
  constexpr int kRuns = 3000;
  for (int r = 0; r < kRuns; ++r) {
    double g = 0.0;
    long steps = 0;
    while (g <= h) {
      const bool second = second_task(random);
      const double s = second ? second_law(random) : first_law(random);
      g = std::max(0.0, g + s - sources[second ? 1 : 0].drift);
      ++steps;
    }
    total += static_cast<double>(steps);
  }
  EXPECT_NEAR(total / kRuns, 300.0, 0.15 * 300.0);
  // Designed as if every step were the first task's, the threshold is another one.
  EXPECT_GT(
      std::abs(DesignThreshold(sources[0].nominal, sources[0].drift, 300.0, ArlMethod::kGamma) - h),
      0.1 * h);
}

// A mixture of two copies of one source is that source's law: the same threshold.
TEST(ThresholdDesign, AMixtureOfOneLawIsThatLaw) {
  std::mt19937_64 random(8);
  std::lognormal_distribution<double> lognormal(-5.0, 0.6);
  Eigen::VectorXd nominal(500);
  for (auto& s : nominal) s = lognormal(random);
  const double nu = DriftFromNominal(nominal, nominal.size(), 1.0).Value();
  // (The Gaussian design shares the mixture code and takes twice the bisections: left out.)
  for (ArlMethod method : {ArlMethod::kGamma, ArlMethod::kEmpirical}) {
    const double single = DesignThreshold(nominal, nu, 200.0, method);
    const double mixed = DesignThreshold(
        {IncrementSource{nominal, nu, 0.25}, IncrementSource{nominal, nu, 0.75}}, 200.0, method);
    EXPECT_NEAR(mixed, single, 1e-9 * single) << ToString(method);
  }
  EXPECT_THROW(DesignThreshold({IncrementSource{nominal, nu, 0.5}}, 200.0, ArlMethod::kGamma),
               InputError);
}

}  // namespace
}  // namespace repmon::monitor
