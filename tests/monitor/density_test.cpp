#include "repmon/monitor/density.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "repmon/monitor/shared_grid.hpp"

namespace repmon::monitor {
namespace {

double GaussianPdf(double x, double mean, double sd) {
  const double u = (x - mean) / sd;
  return std::exp(-0.5 * u * u) / (sd * std::sqrt(2.0 * std::numbers::pi));
}

Eigen::VectorXd Draw(int n, std::uint64_t seed, bool bimodal) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i)
    x(i) = normal(rng) * (bimodal && i % 2 ? 0.3 : 1.0) + (bimodal && i % 2 ? 2.5 : 0.0);
  return x;
}

TEST(Density, OneSampleGivesTheKernelItself) {
  const Grid grid{-3.0, 5.0, 1601};
  const double y = 1.234;
  const double h = 0.4;
  for (auto method : {DensityMethod::kExact, DensityMethod::kBinned}) {
    const Eigen::VectorXd one = Eigen::VectorXd::Constant(1, y);
    const DensityEstimate e = EstimateDensity(one, grid, {{BandwidthRule::kFixed, h}, method});
    double worst = 0.0;
    for (Eigen::Index i = 0; i < grid.size; ++i) {
      worst = std::max(worst, std::abs(e.density(i) - GaussianPdf(grid.Point(i), y, h)));
    }
    // Exact: only renormalisation on the grid (rounding); binned: the linear-binning error of a
    // point between two nodes, about step^2/(8 h^2) of the peak.
    const double tolerance = method == DensityMethod::kExact ? 1e-12 : 2e-4 * GaussianPdf(y, y, h);
    EXPECT_LT(worst, tolerance) << ToString(method);
  }
}

TEST(Density, IntegratesToOneOnTheGrid) {
  const Eigen::VectorXd x = Draw(3000, 1, true);
  const auto estimates = EstimateOnSharedGrid({x});
  EXPECT_NEAR(Integrate(estimates[0].grid, estimates[0].density), 1.0, 1e-12);
  EXPECT_GE(estimates[0].density.minCoeff(), 0.0);
}

class BinnedAgainstExact : public ::testing::TestWithParam<std::tuple<int, bool, BandwidthRule>> {};

TEST_P(BinnedAgainstExact, AgreeWithinOneTenThousandthOfThePeak) {
  const auto [n, bimodal, rule] = GetParam();
  const Eigen::VectorXd x = Draw(n, 42 + static_cast<std::uint64_t>(n), bimodal);
  DensityOptions exact_options{{rule, 0.0}, DensityMethod::kExact};
  DensityOptions binned_options{{rule, 0.0}, DensityMethod::kBinned};
  const auto exact = EstimateOnSharedGrid({x}, exact_options)[0];
  const auto binned = EstimateOnSharedGrid({x}, binned_options)[0];
  ASSERT_EQ(exact.grid.size, kDefaultGridSize);
  const double peak = exact.density.maxCoeff();
  EXPECT_LT((exact.density - binned.density).cwiseAbs().maxCoeff(), 1e-4 * peak);
}

INSTANTIATE_TEST_SUITE_P(Samples, BinnedAgainstExact,
                         ::testing::Values(std::make_tuple(200, false, BandwidthRule::kNormal),
                                           std::make_tuple(1000, true, BandwidthRule::kNormal),
                                           std::make_tuple(20000, true, BandwidthRule::kNormal),
                                           std::make_tuple(5000, true, BandwidthRule::kSilverman),
                                           std::make_tuple(5000, true,
                                                           BandwidthRule::kSheatherJones)));

TEST(Density, BinnedMatchesExactWhenTheKernelNeedsAnFft) {
  // A bandwidth of many grid steps makes the convolution take the FFT path.
  const Eigen::VectorXd x = Draw(2000, 5, true);
  const Grid grid{-6.0, 8.0, 4096};
  const auto exact =
      EstimateDensity(x, grid, {{BandwidthRule::kFixed, 0.8}, DensityMethod::kExact});
  const auto binned =
      EstimateDensity(x, grid, {{BandwidthRule::kFixed, 0.8}, DensityMethod::kBinned});
  // Linear binning moves each sample's kernel by at most step^2/(8 h^2) of its peak; the FFT adds
  // only round-off.
  const double step = grid.Step();
  EXPECT_LT((exact.density - binned.density).cwiseAbs().maxCoeff(),
            step * step / (8.0 * 0.8 * 0.8) * exact.density.maxCoeff());
}

TEST(Density, BinnedMatchesExactWhenTheKernelIsWiderThanTheGrid) {
  // The FFT's zero padding must cover the kernel's reach, not just the grid, or the circular
  // convolution wraps one end's mass onto the other.
  const Eigen::VectorXd x = Draw(500, 21, false);
  for (const double h : {0.5, 3.0, 40.0}) {
    const Grid grid{-1.0, 1.0, 257};
    const auto exact =
        EstimateDensity(x, grid, {{BandwidthRule::kFixed, h}, DensityMethod::kExact});
    const auto binned =
        EstimateDensity(x, grid, {{BandwidthRule::kFixed, h}, DensityMethod::kBinned});
    EXPECT_LT((exact.density - binned.density).cwiseAbs().maxCoeff(),
              1e-4 * exact.density.maxCoeff())
        << "h = " << h;
  }
}

TEST(Density, SamplesOutsideANarrowGridStillContributeTheirTails) {
  const Eigen::VectorXd x = Draw(2000, 9, false);
  const Grid grid{0.5, 1.5, 501};  // most samples lie outside
  const auto exact =
      EstimateDensity(x, grid, {{BandwidthRule::kFixed, 0.3}, DensityMethod::kExact});
  const auto binned =
      EstimateDensity(x, grid, {{BandwidthRule::kFixed, 0.3}, DensityMethod::kBinned});
  EXPECT_LT((exact.density - binned.density).cwiseAbs().maxCoeff(),
            1e-4 * exact.density.maxCoeff());
}

// Overflow cells: the mass beyond a narrow grid's ends is what the same estimate on a wide grid
// holds beyond them (integrated numerically there, an independent route to the kernels' tails),
// grid and cells together hold 1, and on the grid the estimate is the renormalised one scaled.
TEST(Density, OverflowCellsHoldTheMassBeyondTheGrid) {
  const Eigen::VectorXd x = Draw(400, 31, true);
  DensityOptions cells;
  cells.overflow_cells = true;
  cells.method = DensityMethod::kExact;
  for (const auto& [lower, upper] : {std::pair{-0.5, 1.5}, std::pair{-4.0, 2.0}}) {
    const Grid narrow{lower, upper, 801};
    const DensityEstimate kept = EstimateDensity(x, narrow, cells);
    const DensityEstimate wide = EstimateDensity(x, Grid{-12.0, 14.0, 20801}, cells);
    double below = 0.0, above = 0.0;
    const double step = wide.grid.Step();
    for (Eigen::Index g = 0; g + 1 < wide.grid.size; ++g) {
      const double mid = wide.grid.Point(g) + 0.5 * step;
      const double mass = 0.5 * step * (wide.density(g) + wide.density(g + 1));
      if (mid < lower) below += mass;
      if (mid > upper) above += mass;
    }
    EXPECT_NEAR(kept.below, below, 2e-4) << lower;
    EXPECT_NEAR(kept.above, above, 2e-4) << upper;
    EXPECT_NEAR(Integrate(narrow, kept.density) + kept.below + kept.above, 1.0, 1e-12);
    DensityOptions plain = cells;
    plain.overflow_cells = false;
    const DensityEstimate renormalised = EstimateDensity(x, narrow, plain);
    EXPECT_LT((kept.density - (1.0 - kept.below - kept.above) * renormalised.density)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
  // Samples all far beyond the grid: zeros on it, the mass in the upper cell.
  const DensityEstimate far = EstimateDensity(x.array() + 100.0, Grid{-3.0, 3.0, 256}, cells);
  EXPECT_EQ(far.density.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(far.above, 1.0, 1e-15);
  EXPECT_EQ(far.below, 0.0);
}

TEST(Density, IntegerWeightsEqualRepeatedSamples) {
  Eigen::VectorXd x(4);
  x << -1.0, 0.0, 0.5, 2.0;
  Eigen::VectorXd w(4);
  w << 1.0, 3.0, 0.0, 2.0;
  Eigen::VectorXd repeated(6);
  repeated << -1.0, 0.0, 0.0, 0.0, 2.0, 2.0;
  const Grid grid{-4.0, 5.0, 901};
  for (auto method : {DensityMethod::kExact, DensityMethod::kBinned}) {
    const auto weighted = EstimateDensityWithBandwidth(x, grid, 0.5, method, w);
    const auto plain = EstimateDensityWithBandwidth(repeated, grid, 0.5, method);
    EXPECT_LT((weighted.density - plain.density).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Density, ConvergesToTheTrueDensity) {
  const Eigen::VectorXd x = Draw(20000, 3, false);
  const auto e = EstimateOnSharedGrid({x})[0];
  double worst = 0.0;
  for (Eigen::Index i = 0; i < e.grid.size; ++i) {
    worst = std::max(worst, std::abs(e.density(i) - GaussianPdf(e.grid.Point(i), 0.0, 1.0)));
  }
  EXPECT_LT(worst, 0.02);  // bias h^2/2 f'' ~ 0.01 at the mode plus sampling noise
}

TEST(Density, RejectsBadInput) {
  const Grid grid{0.0, 1.0, 100};
  Eigen::VectorXd x(3);
  x << 0.1, std::numeric_limits<double>::quiet_NaN(), 0.3;
  EXPECT_THROW(EstimateDensity(x, grid), repmon::InputError);
  EXPECT_THROW(EstimateDensity(Eigen::VectorXd(), grid), repmon::InputError);
  EXPECT_THROW(EstimateDensity(Eigen::VectorXd::Ones(5), grid), repmon::InputError);
  EXPECT_THROW(EstimateDensityWithBandwidth(Eigen::VectorXd::Ones(5), grid, 0.1,
                                            DensityMethod::kExact, Eigen::VectorXd::Ones(4)),
               repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor

namespace repmon::monitor {
namespace {

// EstimateDensity takes a three-pass route for unweighted data with the normal rule; it must give
// what the general route (bandwidth first, then the binned estimate) gives, also when samples lie
// off the grid on either side.
TEST(Density, NormalRuleFastPathMatchesTheGeneralPath) {
  const Eigen::VectorXd x = Draw(5000, 77, true);
  for (const Grid& grid : {Grid{-5.0, 7.0, 1024}, Grid{-0.5, 1.0, 300}, Grid{2.0, 9.0, 513}}) {
    const DensityEstimate fast = EstimateDensity(x, grid);
    const DensityEstimate general =
        EstimateDensityWithBandwidth(x, grid, SelectBandwidth(x, {}), DensityMethod::kBinned);
    EXPECT_NEAR(fast.bandwidth, general.bandwidth, 1e-12 * general.bandwidth);
    EXPECT_LT((fast.density - general.density).cwiseAbs().maxCoeff(),
              1e-12 * general.density.maxCoeff());
  }
  Eigen::VectorXd bad = x;
  bad(17) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(EstimateDensity(bad, Grid{-5.0, 7.0, 1024}), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
