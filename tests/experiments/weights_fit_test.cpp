// FitWeights and RunWeightsCommand on synthetic labelled logs: the noiseless sech-tanh case
// recovers alpha and beta through the whole path, and a fit that stops early still writes its
// tables and reports a solver failure.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "repmon/error.hpp"
#include "repmon/experiments/weights_command.hpp"

namespace repmon::experiments {
namespace {

// Runs whose speeds sit on the centres of 120 bins over -300..300 rad/s (ten samples each), so
// that binning averages nothing away: the faulty class's mean exceeds the fault-free one by
// w(v) = sech(beta v) tanh(alpha v) times the total variance, so that the Fisher weight
// (m1 - m0) / (s1 + s0) is exactly w(v). Each class is mean +- sd in alternate runs (variance
// sd^2 with Eq. 15's divisor). (With speeds spread over each bin the weights are off by about
// 1 %, and alpha, which trades against the amplitude below the peak, by 20 %.)
LabelledRuns SechTanhRuns(double alpha, double beta) {
  constexpr int kSamples = 1200;
  constexpr double kSd = 0.1;
  LabelledRuns runs;
  for (int r = 0; r < 8; ++r) {
    const bool faulty = r >= 4;
    Eigen::VectorXd speed(kSamples), value(kSamples);
    for (int i = 0; i < kSamples; ++i) {
      const double v = -297.5 + 5.0 * (i / 10);
      speed(i) = v;
      const double w = std::tanh(alpha * v) / std::cosh(beta * v);
      value(i) = (faulty ? w * 2.0 * kSd * kSd : 0.0) + (r % 2 == 0 ? kSd : -kSd);
    }
    runs.labels.push_back(std::to_string(r));
    runs.value.push_back(value);
    runs.speed.push_back(speed);
    runs.faulty.push_back(faulty);
  }
  return runs;
}

TEST(FitWeights, RecoversAlphaAndBetaFromNoiselessSechTanhWeights) {
  WeightsFitOptions options;
  options.statistics = WeightStatistics::kBinned;  // synchronised takes the worst case per bin
  options.bins.bins = 120;
  const WeightsFit f = FitWeights(SechTanhRuns(0.02, 0.05), options, "synthetic");
  ASSERT_TRUE(f.fit.converged) << f.fit.message;
  EXPECT_NEAR(f.fit.weighting.alpha, 0.02, 1e-6);
  EXPECT_NEAR(f.fit.weighting.beta, 0.05, 1e-6);
}

TEST(FitWeights, NeedsTwoExecutionsPerClass) {
  LabelledRuns runs = SechTanhRuns(0.02, 0.05);
  for (std::size_t r = 0; r < 3; ++r) runs.faulty[4 + r] = false;
  EXPECT_THROW(FitWeights(runs, WeightsFitOptions{}, "synthetic"), InputError);
}

TEST(WeightsCommand, AFitThatStopsEarlyWritesItsTablesAndFailsAsASolver) {
  const auto folder = std::filesystem::temp_directory_path() / "repmon_weights_fit_test";
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  const LabelledRuns runs = SechTanhRuns(0.02, 0.05);
  {
    std::ofstream log(folder / "log.csv");
    log << "execution,tau,speed,worn\n";
    for (std::size_t r = 0; r < runs.value.size(); ++r) {
      for (Eigen::Index i = 0; i < runs.value[r].size(); ++i) {
        log << r << ',' << runs.value[r](i) << ',' << runs.speed[r](i) << ','
            << (runs.faulty[r] ? 1 : 0) << '\n';
      }
    }
  }
  WeightsCommandArgs args;
  args.input = (folder / "log.csv").string();
  args.value_column = "tau";
  args.speed_column = "speed";
  args.group_column = "execution";
  args.class_column = "worn";
  args.output_dir = (folder / "out").string();
  args.options.fit.max_iterations = 1;
  EXPECT_THROW(RunWeightsCommand(args), SolverError);
  EXPECT_TRUE(std::filesystem::exists(folder / "out" / "weights.csv"));
  EXPECT_TRUE(std::filesystem::exists(folder / "out" / "fit.json"));
  EXPECT_THROW(ReadFittedWeighting((folder / "out" / "fit.json").string()), InputError);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace repmon::experiments
