// 2-D density estimates: binned against the exact sum with the binning error bound, products of
// 1-D estimates, the trapezoid rule, the bandwidth rule and the Hellinger distance between
// Gaussians against their closed forms.

#include "repmon/monitor/density2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

struct Samples {
  Eigen::VectorXd x, y;
};

// Independent normals N(mx, sx^2) x N(my, sy^2).
Samples NormalSamples(Eigen::Index n, double mx, double sx, double my, double sy, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Samples s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const double a = normal(rng);
    const double b = normal(rng);
    s.x(k) = mx + sx * a;
    s.y(k) = my + sy * b;
  }
  return s;
}

Grid2D SquareGrid(double lo, double hi, Eigen::Index size) {
  return {{lo, hi, size}, {lo, hi, size}};
}

// Bilinear binning replaces each sample's kernel by its bilinear interpolant between the four
// grid points around the sample, so at every grid point the binned sum differs from the exact one
// by at most (dx^2 / 8) max|K_xx| + (dy^2 / 8) max|K_yy| per sample, with max|K_xx| = 1 / hx^2
// for the unit-peak kernel: eps = dx^2 / (8 hx^2) + dy^2 / (8 hy^2). Normalising both by their
// integrals (equal to well below eps) at most doubles the relative bound: |p_b - p_e| <=
// 2 eps n / I, I the exact sum's integral.
TEST(Density2D, BinnedIsWithinTheBinningErrorBoundOfTheExactSum) {
  const Samples s = NormalSamples(3000, 0.0, 1.0, 0.5, 2.0, 11);
  const Grid2D grid{{-5.0, 5.0, 201}, {-8.0, 9.0, 161}};
  Density2DOptions options;
  options.bandwidth = Bandwidth2D{0.3, 0.5};
  const DensityEstimate2D binned = EstimateDensity2D(s.x, s.y, grid, options);
  options.method = DensityMethod::kExact;
  const DensityEstimate2D exact = EstimateDensity2D(s.x, s.y, grid, options);
  const double dx = grid.x.Step(), dy = grid.y.Step();
  const double eps = dx * dx / (8.0 * 0.3 * 0.3) + dy * dy / (8.0 * 0.5 * 0.5);
  // The exact sum's integral: n times the kernel's integral 2 pi hx hy (the grid covers the mass).
  const double integral = 3000.0 * 2.0 * std::numbers::pi * 0.3 * 0.5;
  const double bound = 2.0 * eps * 3000.0 / integral;
  const double error = (binned.density - exact.density).cwiseAbs().maxCoeff();
  EXPECT_LT(error, bound);
  EXPECT_GT(error, 0.0);  // binning is an approximation; the two paths do differ
}

// The binning error is of second order in the step: halving both steps quarters it.
TEST(Density2D, BinnedErrorFallsWithTheSquareOfTheStep) {
  const Samples s = NormalSamples(2000, 0.0, 1.0, 0.0, 1.0, 5);
  Density2DOptions options;
  options.bandwidth = Bandwidth2D{0.25, 0.25};
  auto error_at = [&](Eigen::Index size) {
    const Grid2D grid = SquareGrid(-6.0, 6.0, size);
    Density2DOptions exact = options;
    exact.method = DensityMethod::kExact;
    return (EstimateDensity2D(s.x, s.y, grid, options).density -
            EstimateDensity2D(s.x, s.y, grid, exact).density)
        .cwiseAbs()
        .maxCoeff();
  };
  const double ratio = error_at(97) / error_at(193);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
}

// For samples forming a product set {(a_i, b_j)}, the 2-D estimate with bandwidths (hx, hy) is
// the outer product of the 1-D estimates of {a_i} with hx and {b_j} with hy: the kernel is a
// product, and so is bilinear binning of a product set.
TEST(Density2D, AProductSetGivesTheProductOfTheOneDimensionalEstimates) {
  const Samples a = NormalSamples(60, 0.0, 1.0, 1.0, 0.5, 3);
  const Eigen::Index n = a.x.size();
  Eigen::VectorXd x(n * n), y(n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      x(i * n + j) = a.x(i);
      y(i * n + j) = a.y(j);
    }
  }
  const Grid2D grid{{-4.0, 4.0, 129}, {-1.0, 3.0, 65}};
  for (DensityMethod method : {DensityMethod::kBinned, DensityMethod::kExact}) {
    Density2DOptions options;
    options.bandwidth = Bandwidth2D{0.4, 0.2};
    options.method = method;
    const DensityEstimate2D joint = EstimateDensity2D(x, y, grid, options);
    const DensityEstimate px = EstimateDensityWithBandwidth(a.x, grid.x, 0.4, method);
    const DensityEstimate py = EstimateDensityWithBandwidth(a.y, grid.y, 0.2, method);
    const Eigen::MatrixXd product = px.density * py.density.transpose();
    EXPECT_LT((joint.density - product).cwiseAbs().maxCoeff(), 1e-10 * product.maxCoeff())
        << ToString(method);
  }
}

// The trapezoid rule is exact for functions bilinear on each cell, here x y + 2 x + 1 over
// [0, 2] x [-1, 3]: int x dx = 2 and int y dy = 4 give 8 for x y, 16 for 2 x and 8 for 1: 32.
TEST(Density2D, TheTrapezoidRuleIsExactForBilinearFunctions) {
  const Grid2D grid{{0.0, 2.0, 5}, {-1.0, 3.0, 9}};
  Eigen::MatrixXd f(5, 9);
  for (Eigen::Index i = 0; i < 5; ++i) {
    for (Eigen::Index j = 0; j < 9; ++j) {
      const double x = grid.x.Point(i), y = grid.y.Point(j);
      f(i, j) = x * y + 2.0 * x + 1.0;
    }
  }
  EXPECT_NEAR(Integrate2D(grid, f), 32.0, 1e-12);
}

TEST(Density2D, EstimatesIntegrateToOne) {
  const Samples s = NormalSamples(500, 0.0, 1.0, 0.0, 3.0, 8);
  const Grid2D grid{{-6.0, 6.0, 64}, {-15.0, 15.0, 80}};
  for (DensityMethod method : {DensityMethod::kBinned, DensityMethod::kExact}) {
    Density2DOptions options;
    options.method = method;
    const DensityEstimate2D e = EstimateDensity2D(s.x, s.y, grid, options);
    EXPECT_NEAR(Integrate2D(grid, e.density), 1.0, 1e-12);
    EXPECT_GE(e.density.minCoeff(), 0.0);
  }
}

// Scott's rule per axis against its formula: the standard deviation (n - 1) times n^(-1/6); with
// weights, numpy's weighted deviation and the effective count (sum w)^2 / sum w^2.
TEST(Density2D, ScottsRuleFollowsItsFormula) {
  const Samples s = NormalSamples(400, 1.0, 2.0, -1.0, 0.5, 21);
  const Bandwidth2D h = ScottBandwidth2D(s.x, s.y);
  auto deviation = [](const Eigen::VectorXd& v) {
    return std::sqrt((v.array() - v.mean()).square().sum() / static_cast<double>(v.size() - 1));
  };
  EXPECT_NEAR(h.x, deviation(s.x) * std::pow(400.0, -1.0 / 6.0), 1e-14);
  EXPECT_NEAR(h.y, deviation(s.y) * std::pow(400.0, -1.0 / 6.0), 1e-14);

  // Weighted: scipy's gaussian_kde (numpy's cov with aweights): the deviation
  // sqrt(sum w (x - m)^2 / (V1 - V2 / V1)), V1 = sum w, V2 = sum w^2, m the weighted mean, and the
  // effective count V1^2 / V2.
  Eigen::VectorXd w(400);
  for (Eigen::Index k = 0; k < 400; ++k) w(k) = 0.5 + static_cast<double>(k % 7);
  double v1 = 0.0, v2 = 0.0, weighted_sum = 0.0;
  for (Eigen::Index k = 0; k < 400; ++k) {
    v1 += w(k);
    v2 += w(k) * w(k);
    weighted_sum += w(k) * s.x(k);
  }
  const double mean = weighted_sum / v1;
  double squares = 0.0;
  for (Eigen::Index k = 0; k < 400; ++k) squares += w(k) * (s.x(k) - mean) * (s.x(k) - mean);
  const double expected = std::sqrt(squares / (v1 - v2 / v1)) * std::pow(v1 * v1 / v2, -1.0 / 6.0);
  EXPECT_NEAR(ScottBandwidth2D(s.x, s.y, w).x, expected, 1e-13);
}

// Bhattacharyya coefficient of N(m1, s1^2) and N(m2, s2^2), per axis.
double GaussianOverlap(double m1, double s1, double m2, double s2) {
  const double v = s1 * s1 + s2 * s2;
  return std::sqrt(2.0 * s1 * s2 / v) * std::exp(-(m1 - m2) * (m1 - m2) / (4.0 * v));
}

// The 2-D Hellinger distance of two Gaussian densities given on a fine grid, against the closed
// form sqrt(1 - BC_x BC_y) (diagonal covariances): the quadrature is spectrally accurate.
TEST(Density2D, HellingerOfTwoGaussiansMatchesItsClosedForm) {
  // Wide enough that the truncated mass (beyond 8 standard deviations) is below 1e-14.
  const Grid2D grid{{-10.0, 12.0, 401}, {-16.0, 16.0, 541}};
  auto gaussian = [&](double mx, double sx, double my, double sy) {
    DensityEstimate2D e;
    e.grid = grid;
    e.density.resize(grid.x.size, grid.y.size);
    for (Eigen::Index i = 0; i < grid.x.size; ++i) {
      for (Eigen::Index j = 0; j < grid.y.size; ++j) {
        const double u = (grid.x.Point(i) - mx) / sx, v = (grid.y.Point(j) - my) / sy;
        e.density(i, j) = std::exp(-0.5 * (u * u + v * v)) / (2.0 * std::numbers::pi * sx * sy);
      }
    }
    return e;
  };
  const DensityEstimate2D p = gaussian(0.0, 1.0, 0.0, 2.0);
  const DensityEstimate2D q = gaussian(1.5, 1.3, -0.5, 1.5);
  const double closed =
      std::sqrt(1.0 - GaussianOverlap(0.0, 1.0, 1.5, 1.3) * GaussianOverlap(0.0, 2.0, -0.5, 1.5));
  EXPECT_NEAR(Distance2D(p, q), closed, 1e-10);
  EXPECT_EQ(Distance2D(p, p), 0.0);
  // Bhattacharyya is -log BC.
  EXPECT_NEAR(Distance2D(p, q, Metric::kBhattacharyya),
              -std::log(GaussianOverlap(0.0, 1.0, 1.5, 1.3) * GaussianOverlap(0.0, 2.0, -0.5, 1.5)),
              1e-10);
}

// From samples: the estimates' expectation is the Gaussian convolved with the kernel, N(m, s^2 +
// h^2) per axis, so their Hellinger distance approaches the closed form of the widened Gaussians
// (sampling noise of a few thousandths at 20,000 samples each).
TEST(Density2D, HellingerOfEstimatesApproachesTheWidenedClosedForm) {
  const Samples a = NormalSamples(20000, 0.0, 1.0, 0.0, 2.0, 1);
  const Samples b = NormalSamples(20000, 1.0, 1.0, 0.5, 2.0, 2);
  const Grid2D grid{{-6.0, 7.0, 256}, {-10.0, 11.0, 256}};
  Density2DOptions options;
  options.bandwidth = Bandwidth2D{0.2, 0.4};
  const double h = Distance2D(EstimateDensity2D(a.x, a.y, grid, options),
                              EstimateDensity2D(b.x, b.y, grid, options));
  const double sx = std::sqrt(1.0 + 0.04), sy = std::sqrt(4.0 + 0.16);
  const double closed =
      std::sqrt(1.0 - GaussianOverlap(0.0, sx, 1.0, sx) * GaussianOverlap(0.0, sy, 0.5, sy));
  EXPECT_NEAR(h, closed, 0.01);
}

TEST(Density2D, BadInputIsRefusedWithAReason) {
  const Samples s = NormalSamples(10, 0.0, 1.0, 0.0, 1.0, 4);
  const Grid2D grid = SquareGrid(-3.0, 3.0, 32);
  EXPECT_THROW(EstimateDensity2D(s.x, s.y.head(9), grid), InputError);
  Eigen::VectorXd bad = s.x;
  bad(3) = std::nan("");
  EXPECT_THROW(EstimateDensity2D(bad, s.y, grid), InputError);
  EXPECT_THROW(EstimateDensity2D(s.x, s.y, SquareGrid(-3.0, 3.0, 4096)), InputError);
  EXPECT_THROW(ScottBandwidth2D(s.x, Eigen::VectorXd::Constant(10, 2.0)), InputError);
  // Samples far beyond a small grid with wide kernels: the binning grid would have to reach
  // them (about 250,000 points per axis here); refused before allocating.
  Density2DOptions wide;
  wide.bandwidth = Bandwidth2D{1e3, 1e3};
  EXPECT_THROW(
      EstimateDensity2D(Eigen::VectorXd::Constant(10, 1e6), Eigen::VectorXd::Constant(10, 1e6),
                        SquareGrid(0.0, 1.0, 32), wide),
      InputError);
  const DensityEstimate2D e = EstimateDensity2D(s.x, s.y, grid);
  EXPECT_THROW(Distance2D(e, e, Metric::kWasserstein), InputError);
  EXPECT_THROW(Distance2D(e, EstimateDensity2D(s.x, s.y, SquareGrid(-3.0, 3.0, 33))), InputError);
}

// The embedding's distance is Distance2D's sum rearranged (sqrt(w p) - sqrt(w q))^2 = w (sqrt p -
// sqrt q)^2: the two agree to round-off, for near and far pairs.
TEST(Density2D, HellingerFromEmbeddingsIsDistance2D) {
  const Grid2D grid{{-6.0, 7.0, 90}, {-9.0, 10.0, 70}};
  const Samples a = NormalSamples(2000, 0.0, 1.0, 0.0, 2.0, 21);
  const Samples b = NormalSamples(2000, 0.1, 1.0, 0.0, 2.1, 22);
  const Samples c = NormalSamples(2000, 3.0, 0.7, -2.0, 1.0, 23);
  const DensityEstimate2D pa = EstimateDensity2D(a.x, a.y, grid);
  const DensityEstimate2D pb = EstimateDensity2D(b.x, b.y, grid);
  const DensityEstimate2D pc = EstimateDensity2D(c.x, c.y, grid);
  for (const auto* q : {&pb, &pc}) {
    const double direct = Distance2D(pa, *q);
    const double embedded =
        HellingerFromEmbeddings(HellingerEmbedding2D(pa), HellingerEmbedding2D(*q));
    EXPECT_NEAR(embedded, direct, 1e-12 * std::max(1.0, direct));
  }
  EXPECT_EQ(HellingerFromEmbeddings(HellingerEmbedding2D(pa), HellingerEmbedding2D(pa)), 0.0);
  EXPECT_THROW(HellingerFromEmbeddings(Eigen::VectorXd::Ones(3), Eigen::VectorXd::Ones(4)),
               InputError);
}

// With a y-grid that holds every kernel whole, integrating the exact 2-D sum over y leaves the
// exact 1-D sum on x (each product kernel's y factor integrates to 1, to the trapezoid rule's
// spectrally small error on a Gaussian): the marginal is the 1-D estimate with the x bandwidth.
TEST(Density2D, MarginalsOfTheExactSumAreTheOneDimensionalEstimates) {
  const Samples s = NormalSamples(1500, 1.0, 1.5, -0.5, 0.8, 31);
  const Grid2D grid{{-8.0, 10.0, 181}, {-7.0, 6.0, 131}};
  Density2DOptions options;
  options.bandwidth = Bandwidth2D{0.4, 0.25};
  options.method = DensityMethod::kExact;
  const DensityEstimate2D joint = EstimateDensity2D(s.x, s.y, grid, options);
  for (const bool along_x : {true, false}) {
    const DensityEstimate marginal = along_x ? MarginalX(joint) : MarginalY(joint);
    DensityOptions one;
    one.bandwidth = BandwidthSpec{BandwidthRule::kFixed, along_x ? 0.4 : 0.25};
    one.method = DensityMethod::kExact;
    const DensityEstimate direct =
        EstimateDensity(along_x ? s.x : s.y, along_x ? grid.x : grid.y, one);
    EXPECT_EQ(marginal.grid, direct.grid);
    EXPECT_NEAR(Integrate(marginal.grid, marginal.density), 1.0, 1e-12);
    EXPECT_LT((marginal.density - direct.density).cwiseAbs().maxCoeff(),
              1e-9 * direct.density.maxCoeff())
        << (along_x ? "x" : "y");
  }
}

TEST(Density2D, TrapezoidWeightsGiveTheTrapezoidRule) {
  const Grid grid{-1.0, 2.0, 31};
  const Eigen::VectorXd v = grid.Points().array().square().exp();
  EXPECT_NEAR(TrapezoidWeights(grid).dot(v), Integrate(grid, v), 1e-13 * Integrate(grid, v));
  EXPECT_NEAR(TrapezoidWeights(grid).sum(), 3.0, 1e-14);
}

}  // namespace
}  // namespace repmon::monitor
