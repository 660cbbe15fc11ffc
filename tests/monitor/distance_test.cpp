#include "repmon/monitor/distance.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "repmon/monitor/indicators.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::monitor {
namespace {

Eigen::VectorXd Gaussian(const Grid& grid, double mean, double sd) {
  return grid.Points().unaryExpr([&](double x) {
    const double u = (x - mean) / sd;
    return std::exp(-0.5 * u * u) / (sd * std::sqrt(2.0 * std::numbers::pi));
  });
}

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

struct GaussianPair {
  double m1, s1, m2, s2;
};

void PrintTo(const GaussianPair& g, std::ostream* os) {
  *os << "N(" << g.m1 << ", " << g.s1 << "^2) vs N(" << g.m2 << ", " << g.s2 << "^2)";
}

class ClosedForms : public ::testing::TestWithParam<GaussianPair> {};

TEST_P(ClosedForms, HellingerOfTwoGaussians) {
  const auto [m1, s1, m2, s2] = GetParam();
  const Grid grid{-20.0, 20.0, 8001};
  const double v = s1 * s1 + s2 * s2;
  const double h2 =
      1.0 - std::sqrt(2.0 * s1 * s2 / v) * std::exp(-(m1 - m2) * (m1 - m2) / (4.0 * v));
  EXPECT_NEAR(Distance(grid, Gaussian(grid, m1, s1), Gaussian(grid, m2, s2)), std::sqrt(h2), 1e-6);
}

TEST_P(ClosedForms, KullbackLeiblerOfTwoGaussians) {
  const auto [m1, s1, m2, s2] = GetParam();
  const Grid grid{-20.0, 20.0, 8001};
  const double kl = std::log(s2 / s1) + (s1 * s1 + (m1 - m2) * (m1 - m2)) / (2 * s2 * s2) - 0.5;
  EXPECT_NEAR(
      Distance(grid, Gaussian(grid, m1, s1), Gaussian(grid, m2, s2), Metric::kKullbackLeibler), kl,
      1e-6);
}

TEST_P(ClosedForms, BhattacharyyaOfTwoGaussians) {
  const auto [m1, s1, m2, s2] = GetParam();
  const Grid grid{-20.0, 20.0, 8001};
  const double v = s1 * s1 + s2 * s2;
  const double db = 0.25 * (m1 - m2) * (m1 - m2) / v + 0.5 * std::log(v / (2 * s1 * s2));
  EXPECT_NEAR(
      Distance(grid, Gaussian(grid, m1, s1), Gaussian(grid, m2, s2), Metric::kBhattacharyya), db,
      1e-6);
}

INSTANTIATE_TEST_SUITE_P(Pairs, ClosedForms,
                         ::testing::Values(GaussianPair{0, 1, 0, 1}, GaussianPair{0, 1, 1, 1},
                                           GaussianPair{0, 1, 0.1, 1.3},
                                           GaussianPair{-2, 0.5, 3, 2},
                                           GaussianPair{1, 0.7, -1, 0.4}));

TEST(Distance, TotalVariationOfEqualVarianceGaussians) {
  const Grid grid{-20.0, 20.0, 16001};
  const double d = 1.3;
  // Closed form 2 Phi(d / 2) - 1; the kink where p = q costs the trapezoid rule O(step^2).
  EXPECT_NEAR(Distance(grid, Gaussian(grid, 0, 1), Gaussian(grid, d, 1), Metric::kTotalVariation),
              2 * NormalCdf(d / 2) - 1, 1e-6);
}

// W1 between two Gaussians of one sd is the shift of their means; the largest CDF gap is
// 2 Phi(d / 2) - 1, at the midpoint.
TEST(Distance, WassersteinAndKolmogorovSmirnovOfShiftedGaussians) {
  const Grid grid{-20.0, 20.0, 16001};
  for (double d : {0.3, 1.3, 6.0}) {
    const Eigen::VectorXd p = Gaussian(grid, 0, 1), q = Gaussian(grid, d, 1);
    EXPECT_NEAR(Distance(grid, p, q, Metric::kWasserstein), d, 1e-6) << d;
    EXPECT_NEAR(Distance(grid, q, p, Metric::kWasserstein), d, 1e-6) << d;
    EXPECT_NEAR(Distance(grid, p, q, Metric::kKolmogorovSmirnov), 2 * NormalCdf(d / 2) - 1, 1e-6)
        << d;
  }
  // Unlike the overlap distances, W1 keeps ranking shifts once the supports are apart.
  const Eigen::VectorXd far = Gaussian(grid, 8, 0.1), farther = Gaussian(grid, 12, 0.1);
  const Eigen::VectorXd origin = Gaussian(grid, 0, 0.1);
  EXPECT_NEAR(Distance(grid, origin, far), Distance(grid, origin, farther), 1e-12);
  EXPECT_NEAR(Distance(grid, origin, farther, Metric::kWasserstein), 12.0, 1e-6);
  EXPECT_NEAR(Distance(grid, origin, far, Metric::kWasserstein), 8.0, 1e-6);
}

TEST(Distance, DisjointSupportsAreAsFarAsPossible) {
  const Grid grid{-10.0, 10.0, 4001};
  const Eigen::VectorXd p = Gaussian(grid, -5, 0.1);
  const Eigen::VectorXd q = Gaussian(grid, 5, 0.1);
  EXPECT_NEAR(Distance(grid, p, q), 1.0, 1e-12);
  EXPECT_NEAR(Distance(grid, p, q, Metric::kTotalVariation), 1.0, 1e-9);
  EXPECT_NEAR(Distance(grid, p, q, Metric::kJensenShannon), std::log(2.0), 1e-9);
}

TEST(Distance, SelfDistanceIsExactlyZeroAndBoundsHoldOnRandomInput) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Grid grid{0.0, 1.0, 257};
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd p(grid.size);
    Eigen::VectorXd q(grid.size);
    for (Eigen::Index i = 0; i < grid.size; ++i) {
      p(i) = std::pow(uniform(rng), 3);
      q(i) = trial % 10 == 0 ? 0.0 : uniform(rng);  // some q with no mass where p has it
    }
    q(0) = 1.0;
    p /= Integrate(grid, p);
    q /= Integrate(grid, q);
    for (auto metric : {Metric::kHellinger, Metric::kKullbackLeibler, Metric::kJensenShannon,
                        Metric::kTotalVariation, Metric::kBhattacharyya, Metric::kWasserstein,
                        Metric::kKolmogorovSmirnov}) {
      EXPECT_EQ(Distance(grid, p, p, metric), 0.0) << ToString(metric);
      const double d = Distance(grid, p, q, metric);
      EXPECT_GE(d, 0.0);
      EXPECT_TRUE(std::isfinite(d));
      if (metric == Metric::kHellinger || metric == Metric::kTotalVariation ||
          metric == Metric::kKolmogorovSmirnov) {
        EXPECT_LE(d, 1.0);
      }
      if (metric == Metric::kJensenShannon) {
        EXPECT_LE(d, std::log(2.0));
      }
    }
    // Symmetry where the metric is symmetric.
    EXPECT_DOUBLE_EQ(Distance(grid, p, q), Distance(grid, q, p));
  }
}

TEST(Distance, HellingerObeysTheTriangleInequalityOfEq5) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::VectorXd> sets;
  for (int j = 0; j < 12; ++j) {
    Eigen::VectorXd x(500);
    for (auto& v : x) v = normal(rng) * (1.0 + 0.05 * j) + 0.1 * j;
    sets.push_back(x);
  }
  const auto estimates = EstimateOnSharedGrid(sets);
  const Eigen::VectorXd to_reference = DistanceToReference(estimates);
  const Eigen::VectorXd increments = ConsecutiveIncrements(estimates);
  ASSERT_EQ(increments.size(), 11);
  EXPECT_EQ(to_reference(0), 0.0);
  double accumulated = 0.0;
  for (Eigen::Index j = 1; j < 12; ++j) {
    accumulated += increments(j - 1);
    EXPECT_LE(to_reference(j), accumulated + 1e-12);
  }
}

TEST(Distance, RejectsEstimatesOnDifferentGrids) {
  const auto a = EstimateDensity(Eigen::VectorXd::LinSpaced(50, 0, 1), Grid{-1, 2, 100});
  const auto b = EstimateDensity(Eigen::VectorXd::LinSpaced(50, 0, 1), Grid{-1, 2.5, 100});
  EXPECT_THROW(Distance(a, b), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
