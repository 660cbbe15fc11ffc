#include "repmon/monitor/grid.hpp"
#include "repmon/error.hpp"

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
  EXPECT_FALSE((Grid{0.0, INFINITY, 10}).IsValid(&why));
  EXPECT_TRUE((Grid{0.0, 1.0, 3}).IsValid(&why));
}

TEST(Grid, CoveringGridPadsTheDataRange) {
  const Grid grid = CoveringGrid(-1.0, 2.0, 0.5, 101);
  EXPECT_DOUBLE_EQ(grid.lower, -1.5);
  EXPECT_DOUBLE_EQ(grid.upper, 2.5);
  EXPECT_THROW(CoveringGrid(2.0, 1.0, 0.0, 10), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
