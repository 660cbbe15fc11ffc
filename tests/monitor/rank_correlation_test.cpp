#include "repmon/monitor/rank_correlation.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace repmon::monitor {
namespace {

Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

TEST(RankCorrelation, TiesShareTheAverageRank) {
  const Eigen::VectorXd ranks = AverageRanks(Vec({3.0, 1.0, 3.0, 2.0, 3.0}));
  EXPECT_TRUE(ranks.isApprox(Vec({4.0, 1.0, 4.0, 2.0, 4.0})));
}

TEST(RankCorrelation, WithoutTiesMatchesTheSquaredRankDifferenceFormula) {
  // rho = 1 - 6 sum d^2 / (n (n^2 - 1)) holds exactly without ties: d = (-1, 1, -1, 1, 0).
  EXPECT_NEAR(SpearmanCorrelation(Vec({1, 2, 3, 4, 5}), Vec({2, 1, 4, 3, 5})),
              1.0 - 6.0 * 4.0 / (5.0 * 24.0), 1e-15);
}

TEST(RankCorrelation, WithTiesIsPearsonOfAverageRanks) {
  // Ranks (2, 2, 2, 4, 5.5, 5.5) and (1, 3, 2, 4, 6, 5): covariance 15, variances 15 and 17.5
  // (sums of squared deviations), so rho = sqrt(6/7).
  EXPECT_NEAR(SpearmanCorrelation(Vec({0, 0, 0, 1, 2, 2}), Vec({1, 3, 2, 4, 6, 5})),
              std::sqrt(6.0 / 7.0), 1e-15);
}

TEST(RankCorrelation, InvariantUnderMonotoneTransforms) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal;
  Eigen::VectorXd x(50), y(50);
  for (Eigen::Index i = 0; i < 50; ++i) {
    x(i) = normal(rng);
    y(i) = x(i) + 0.7 * normal(rng);
  }
  const double rho = SpearmanCorrelation(x, y);
  EXPECT_GT(rho, 0.0);
  EXPECT_LT(rho, 1.0);
  EXPECT_NEAR(SpearmanCorrelation(x.array().exp().matrix(), y.array().cube().matrix()), rho, 1e-15);
  EXPECT_NEAR(SpearmanCorrelation(x, -y), -rho, 1e-15);
  EXPECT_DOUBLE_EQ(SpearmanCorrelation(x, x.array().exp().matrix()), 1.0);
}

TEST(RankCorrelation, ConstantInputHasNoCorrelationAndBadInputThrows) {
  EXPECT_TRUE(std::isnan(SpearmanCorrelation(Vec({1, 1, 1}), Vec({1, 2, 3}))));
  EXPECT_THROW(SpearmanCorrelation(Vec({1, 2}), Vec({1, 2, 3})), repmon::InputError);
  EXPECT_THROW(SpearmanCorrelation(Vec({1}), Vec({1})), repmon::InputError);
  EXPECT_THROW(SpearmanCorrelation(Vec({1, std::numeric_limits<double>::quiet_NaN()}), Vec({1, 2})),
               repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
