#include "repmon/monitor/grid.hpp"
#include "repmon/error.hpp"
#include "repmon/monitor/shared_grid.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace repmon::monitor {
namespace {

TEST(Grid, PointsAreEquallySpacedAndIncludeBothEnds) {
  const Grid grid{-2.0, 3.0, 11};
  EXPECT_DOUBLE_EQ(grid.Step(), 0.5);
  const Eigen::VectorXd points = grid.Points();
  EXPECT_DOUBLE_EQ(points(0), -2.0);
  EXPECT_DOUBLE_EQ(points(10), 3.0);
  EXPECT_DOUBLE_EQ(grid.Point(4), 0.0);
}

TEST(Grid, TrapezoidIsExactForLinearFunctions) {
  const Grid grid{0.0, 2.0, 7};
  const Eigen::VectorXd f = (3.0 * grid.Points()).array() + 1.0;  // int_0^2 3x+1 = 8
  EXPECT_NEAR(Integrate(grid, f), 8.0, 1e-14);
}

TEST(Grid, RejectsDegenerateGrids) {
  std::string why;
  EXPECT_FALSE((Grid{1.0, 1.0, 10}).IsValid(&why));
  EXPECT_FALSE((Grid{0.0, 1.0, 2}).IsValid(&why));
  EXPECT_FALSE((Grid{0.0, std::numeric_limits<double>::infinity(), 10}).IsValid(&why));
  EXPECT_TRUE((Grid{0.0, 1.0, 3}).IsValid(&why));
}

TEST(Grid, CoveringGridPadsTheDataRange) {
  const Grid grid = CoveringGrid(-1.0, 2.0, 0.5, 101);
  EXPECT_DOUBLE_EQ(grid.lower, -1.5);
  EXPECT_DOUBLE_EQ(grid.upper, 2.5);
  EXPECT_THROW(CoveringGrid(2.0, 1.0, 0.0, 10), repmon::InputError);
}

}  // namespace
// kAutoGridSize: the smallest power of two from 1,024 up with the narrowest bandwidth at least
// 4 grid steps. A narrow cluster inside a wide one needs a fine grid (here about 2^17 points,
// below the 2^20 cap).
TEST(SharedGrid, AutoSizeIsTheSmallestPowerOfTwoResolvingTheNarrowestBandwidth) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd wide(500), narrow(500);
  for (auto& v : wide) v = 100.0 * normal(rng);
  for (auto& v : narrow) v = 0.1 * normal(rng);
  const std::vector<Eigen::VectorXd> sets = {wide, narrow};
  SharedGridOptions automatic;
  automatic.grid_size = kAutoGridSize;
  const auto estimates = EstimateOnSharedGrid(sets, {}, automatic);
  const Eigen::Index size = estimates.front().grid.size;
  EXPECT_GE(NarrowestBandwidthInSteps(estimates), kAutoStepsPerBandwidth);
  EXPECT_GT(size, kDefaultGridSize);
  EXPECT_EQ(size & (size - 1), 0) << size;  // a power of two
  // Half as many points would not do.
  SharedGridOptions half;
  half.grid_size = size / 2;
  EXPECT_LT(NarrowestBandwidthInSteps(EstimateOnSharedGrid(sets, {}, half)),
            kAutoStepsPerBandwidth);
  // Data a default grid resolves keep the default size.
  const std::vector<Eigen::VectorXd> easy = {wide};
  EXPECT_EQ(EstimateOnSharedGrid(easy, {}, automatic).front().grid.size, kDefaultGridSize);
}

}  // namespace repmon::monitor
