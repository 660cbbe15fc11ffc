// The design pooled over a fleet's streams: the Kruskal-Wallis level test against hand-worked
// cases, the pooled drift against the formula on the streams' increments together, and a fleet
// of one stream designed exactly as that stream alone.

#include "repmon/monitor/pooled_design.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

Eigen::VectorXd Values(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v(i++) = x;
  return v;
}

// {1, 2} against {3, 4}: rank sums 3 and 7, H = 12 / 20 (9/2 + 49/2) - 15 = 2.4; one degree of
// freedom, so p = P(chi2_1 > 2.4) = erfc(sqrt(1.2)).
TEST(KruskalWallis, TwoSeparatedPairsByHand) {
  const auto test = KruskalWallisTest({Values({2, 1}), Values({4, 3})});
  ASSERT_TRUE(test);
  EXPECT_EQ(test->streams, 2);
  EXPECT_EQ(test->values, 4);
  EXPECT_NEAR(test->statistic, 2.4, 1e-12);
  EXPECT_NEAR(test->p_value, std::erfc(std::sqrt(1.2)), 1e-10);
}

// {1, 1} against {1, 2}: midranks 2, 2 | 2, 4, H0 = 12 / 20 (16/2 + 36/2) - 15 = 0.6, the tie
// of three gives 1 - 24 / 60 = 0.6, so H = 1 and p = erfc(sqrt(1/2)).
TEST(KruskalWallis, TiesAreCorrected) {
  const auto test = KruskalWallisTest({Values({1, 1}), Values({1, 2})});
  ASSERT_TRUE(test);
  EXPECT_NEAR(test->statistic, 1.0, 1e-12);
  EXPECT_NEAR(test->p_value, std::erfc(std::sqrt(0.5)), 1e-10);
}

// Three groups: two degrees of freedom, where P(chi2_2 > H) = exp(-H / 2). An empty group does
// not count; one group, or values all equal, give no test.
TEST(KruskalWallis, ThreeGroupsAndTheCasesWithoutATest) {
  // Ranks: A {1, 2, 3}, B {4, 5, 6}, C {7, 8, 9}: sums 6, 15, 24; H = 12 / 90 (12 + 75 + 192) - 30.
  const auto test = KruskalWallisTest(
      {Values({0.1, 0.2, 0.3}), Eigen::VectorXd(), Values({1, 2, 3}), Values({7, 8, 9})});
  ASSERT_TRUE(test);
  const double h = 12.0 / 90.0 * 279.0 - 30.0;
  EXPECT_EQ(test->streams, 3);
  EXPECT_NEAR(test->statistic, h, 1e-12);
  EXPECT_NEAR(test->p_value, std::exp(-h / 2.0), 1e-10);
  EXPECT_FALSE(KruskalWallisTest({Values({1, 2, 3})}));
  EXPECT_FALSE(KruskalWallisTest({Values({1, 1}), Values({1, 1, 1})}));
  EXPECT_THROW(
      KruskalWallisTest({Values({1, std::numeric_limits<double>::quiet_NaN()}), Values({1, 2})}),
      InputError);
}

std::vector<Eigen::VectorXd> Stream(double mean, std::uint64_t seed, int executions = 14,
                                    Eigen::Index samples = 300) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Eigen::VectorXd> out;
  for (int j = 0; j < executions; ++j) {
    Eigen::VectorXd x(samples);
    for (auto& v : x) v = mean + noise(random);
    out.push_back(x);
  }
  return out;
}

PipelineOptions Deferred(PipelineOptions options) {
  options.defer_threshold = true;
  return options;
}

// The pooled drift is mean + kappa sd (n - 1) of every stream's nominal increments together,
// and applying it recomputes each stream's CUSUM from its own increments.
TEST(PooledDesign, TheDriftPoolsEveryStreamsNominalIncrements) {
  PipelineOptions options;
  options.nominal = 5;
  options.kappa = 1.5;
  options.threshold = 0.05;
  std::vector<PipelineResult> runs;
  for (std::uint64_t s = 0; s < 3; ++s) {
    runs.push_back(
        MonitorExecutions(Stream(0.1 * static_cast<double>(s), 70 + s), Deferred(options)));
    EXPECT_FALSE(runs.back().threshold);  // deferred: no threshold, no alarm yet
    EXPECT_EQ(runs.back().cusum.alarm_count, 0);
  }
  std::vector<double> all;
  for (const PipelineResult& run : runs) {
    for (Eigen::Index k = 0; k < options.nominal - 1; ++k) all.push_back(run.increments(k));
  }
  double mean = 0.0, squares = 0.0;
  for (const double d : all) mean += d / static_cast<double>(all.size());
  for (const double d : all) squares += (d - mean) * (d - mean);
  const double sd = std::sqrt(squares / static_cast<double>(all.size() - 1));
  const PooledDesign design =
      DesignPooled({&runs[0], &runs[1], &runs[2]}, {"a", "b", "c"}, options);
  ASSERT_EQ(design.tasks.size(), 1u);
  EXPECT_EQ(design.tasks[0].increments, 12);
  EXPECT_EQ(design.tasks[0].streams, 3);
  EXPECT_NEAR(design.tasks[0].drift.mean, mean, 1e-15);
  EXPECT_NEAR(design.tasks[0].drift.standard_deviation, sd, 1e-15);
  EXPECT_NEAR(design.tasks[0].drift.Value(), mean + 1.5 * sd, 1e-15);
  ASSERT_TRUE(design.threshold);
  EXPECT_EQ(*design.threshold, 0.05);
  ApplyPooledDesign(design, options, runs[1]);
  double g = 0.0;
  for (Eigen::Index k = 0; k < runs[1].increments.size(); ++k) {
    g = std::max(0.0, g + runs[1].increments(k) - design.tasks[0].drift.Value());
    EXPECT_NEAR(runs[1].cusum.statistic(k), g, 1e-12);
    EXPECT_EQ(runs[1].cusum.alarm(k), g > 0.05);
  }
  EXPECT_EQ(runs[1].threshold, design.threshold);
}

// A fleet of one stream is designed exactly as that stream alone: the resampled design draws
// nothing to choose or leave its stream, and the i.i.d. ones see the same increments.
TEST(PooledDesign, OneStreamIsDesignedAsItWouldBeAlone) {
  for (const ArlMethod method : {ArlMethod::kResampled, ArlMethod::kGamma}) {
    SCOPED_TRACE(ToString(method));
    PipelineOptions options;
    options.nominal = 10;
    options.kappa = 1.0;
    options.arl = 150.0;
    options.arl_method = method;
    options.simulation.paths = 500;
    const std::vector<Eigen::VectorXd> executions = Stream(0.0, 5, 20);
    const PipelineResult alone = MonitorExecutions(executions, options);
    PipelineResult pooled = MonitorExecutions(executions, Deferred(options));
    const PooledDesign design = DesignPooled({&pooled}, {"only"}, options);
    ApplyPooledDesign(design, options, pooled);
    ASSERT_TRUE(alone.threshold && pooled.threshold);
    EXPECT_EQ(*pooled.threshold, *alone.threshold);
    EXPECT_EQ(pooled.tasks[0].drift.Value(), alone.tasks[0].drift.Value());
    EXPECT_EQ(pooled.cusum.statistic, alone.cusum.statistic);
  }
}

// Alike streams pass the level test; streams of different levels fail it. The guarantee is
// refused, and so is an online run's pipeline asked to defer its threshold.
TEST(PooledDesign, StreamsOfDifferentLevelsAreToldApart) {
  PipelineOptions options;
  options.nominal = 8;
  options.kappa = 1.0;
  options.arl = 200.0;
  options.simulation.paths = 400;
  std::vector<PipelineResult> alike, apart;
  for (std::uint64_t s = 0; s < 3; ++s) {
    alike.push_back(MonitorExecutions(Stream(0.0, 300 + s), Deferred(options)));
    // Fewer samples per execution in one stream: its estimates are noisier, so its increments
    // are larger than the others'.
    apart.push_back(
        MonitorExecutions(Stream(0.0, 400 + s, 14, s == 2 ? 40 : 300), Deferred(options)));
  }
  const std::vector<std::string> names = {"a", "b", "c"};
  const PooledDesign same = DesignPooled({&alike[0], &alike[1], &alike[2]}, names, options);
  ASSERT_TRUE(same.tasks[0].level);
  EXPECT_FALSE(same.tasks[0].level->Differ()) << same.tasks[0].level->p_value;
  ASSERT_TRUE(same.threshold);
  EXPECT_GT(*same.threshold, 0.0);
  const PooledDesign different = DesignPooled({&apart[0], &apart[1], &apart[2]}, names, options);
  ASSERT_TRUE(different.tasks[0].level);
  EXPECT_TRUE(different.tasks[0].level->Differ()) << different.tasks[0].level->p_value;
  PipelineOptions guaranteed = options;
  guaranteed.arl_guarantee = 0.9;
  EXPECT_THROW(DesignPooled({&alike[0]}, {"a"}, guaranteed), InputError);
  OnlineState state;
  EXPECT_THROW(StartOnlineMonitoring(Stream(0.0, 1), Deferred(options), {}, {}, state), InputError);
}

}  // namespace
}  // namespace repmon::monitor
