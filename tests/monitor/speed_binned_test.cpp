// Speed-binned class statistics against a direct computation per bin.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/monitor/speed_binned.hpp"

namespace repmon::monitor {
namespace {

struct Log {
  Eigen::VectorXd value, speed;
  Eigen::Array<bool, Eigen::Dynamic, 1> faulty;
};

Log RandomLog(int n) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> speed(-350.0, 350.0);
  Log log{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::Array<bool, Eigen::Dynamic, 1>(n)};
  for (int i = 0; i < n; ++i) {
    log.faulty(i) = i % 3 == 0;
    log.speed(i) = speed(random);
    log.value(i) = 0.01 * log.speed(i) + (log.faulty(i) ? 0.3 : 0.0) + noise(random);
  }
  return log;
}

TEST(SpeedBinned, MatchesADirectComputationPerBin) {
  const Log log = RandomLog(5000);
  WorstCaseOptions options;
  options.bins = 14;
  options.min_samples_per_bin = 40;
  const BinnedClassStatistics s = ComputeBinnedClassStatistics(log.value, log.speed, log.faulty,
                                                               options, WeightCriterion::kFisher);
  const double width = (options.speed_max - options.speed_min) / static_cast<double>(options.bins);
  for (Eigen::Index b = 0; b < options.bins; ++b) {
    const double low = options.speed_min + static_cast<double>(b) * width;
    std::vector<double> members[2];
    for (Eigen::Index i = 0; i < log.value.size(); ++i) {
      if (log.speed(i) >= low && log.speed(i) < low + width) {
        members[log.faulty(i) ? 1 : 0].push_back(log.value(i));
      }
    }
    double mean[2], variance[2];
    for (int c = 0; c < 2; ++c) {
      ASSERT_EQ(s.count[c](b), static_cast<int>(members[c].size())) << "bin " << b;
      double sum = 0.0;
      for (double v : members[c]) sum += v;
      mean[c] = sum / static_cast<double>(members[c].size());
      double squares = 0.0;
      for (double v : members[c]) squares += (v - mean[c]) * (v - mean[c]);
      variance[c] = squares / static_cast<double>(members[c].size());
      EXPECT_NEAR(s.mean[c](b), mean[c], 1e-12);
      EXPECT_NEAR(s.variance[c](b), variance[c], 1e-12);
    }
    const bool enough = members[0].size() >= 40 && members[1].size() >= 40;
    if (enough) {
      EXPECT_NEAR(s.weight(b), (mean[1] - mean[0]) / (variance[0] + variance[1]), 1e-12);
    } else {
      EXPECT_TRUE(std::isnan(s.weight(b))) << "bin " << b << " has too few samples";
    }
  }
}

TEST(SpeedBinned, MeanDifferenceCriterionAndSpeedsOutsideTheRange) {
  Log log = RandomLog(3000);
  WorstCaseOptions options;
  options.bins = 6;
  const BinnedClassStatistics s = ComputeBinnedClassStatistics(
      log.value, log.speed, log.faulty, options, WeightCriterion::kMeanDifference);
  int counted = 0, inside = 0;
  for (int c = 0; c < 2; ++c) counted += s.count[c].sum();
  for (double v : log.speed) inside += v >= -300.0 && v < 300.0;
  EXPECT_EQ(counted, inside) << "speeds outside [-300, 300) are left out";
  for (Eigen::Index b = 0; b < options.bins; ++b) {
    EXPECT_NEAR(s.weight(b), s.mean[1](b) - s.mean[0](b), 1e-15);
  }
}

TEST(SpeedBinned, RejectsMismatchedAndNonFiniteInput) {
  Log log = RandomLog(100);
  const WorstCaseOptions options;
  EXPECT_THROW(ComputeBinnedClassStatistics(log.value.head(99), log.speed, log.faulty, options,
                                            WeightCriterion::kFisher),
               InputError);
  log.speed(7) = std::nan("");
  EXPECT_THROW(ComputeBinnedClassStatistics(log.value, log.speed, log.faulty, options,
                                            WeightCriterion::kFisher),
               InputError);
}

}  // namespace
}  // namespace repmon::monitor
