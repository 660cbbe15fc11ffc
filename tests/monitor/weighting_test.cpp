#include "repmon/monitor/weighting.hpp"
#include "repmon/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace repmon::monitor {
namespace {

TEST(Weighting, SechTanhIsItsFormulaAndOdd) {
  const SechTanhWeighting w{0.0145, 0.0455, 1.0};
  for (double v : {0.0, 3.0, 24.9, 100.0, 290.0}) {
    const double expected =
        (2.0 / (std::exp(0.0455 * v) + std::exp(-0.0455 * v))) * std::tanh(0.0145 * v);
    EXPECT_NEAR(w(v), expected, 1e-15);
    EXPECT_DOUBLE_EQ(w(-v), -w(v));
  }
}

TEST(Weighting, ThePapersCurvePeaksAt25RadPerSecond) {
  // alpha = 1.45e-2, beta = 4.55e-2 (the paper's fit). Reference values from SciPy
  // (minimize_scalar and brentq at 1e-10): peak 24.86904, half maximum 7.39189 to 56.96728;
  // the design rounds them to 24.9, 7.4 and 56.9.
  const SechTanhWeighting paper;
  EXPECT_NEAR(paper.PeakSpeed(), 24.869037, 1e-5);
  const auto [lo, hi] = paper.HalfMaximumBand();
  EXPECT_NEAR(lo, 7.391891, 1e-5);
  EXPECT_NEAR(hi, 56.967284, 1e-5);
  // The derivative vanishes at the peak (central difference).
  const double v = paper.PeakSpeed();
  EXPECT_NEAR((paper(v + 1e-4) - paper(v - 1e-4)) / 2e-4, 0.0, 1e-8);
}

TEST(Weighting, ParsesDefaultAndExplicitParameters) {
  EXPECT_DOUBLE_EQ(ParseSechTanh("sech-tanh").beta, 4.55e-2);
  const auto w = ParseSechTanh("sech-tanh:0.02,0.05");
  EXPECT_DOUBLE_EQ(w.alpha, 0.02);
  EXPECT_DOUBLE_EQ(w.beta, 0.05);
  EXPECT_THROW(ParseSechTanh("sech-tanh:0.02"), repmon::InputError);
  EXPECT_THROW(ParseSechTanh("gauss"), repmon::InputError);
  EXPECT_THROW(ParseSechTanh("sech-tanh:-1,0.05"), repmon::InputError);
}

TEST(Weighting, ApplyIsTheHadamardProduct) {
  Eigen::VectorXd y(3), w(3);
  y << 1.0, -2.0, 3.0;
  w << 0.5, 0.5, -1.0;
  const Eigen::VectorXd out = ApplyWeighting(y, w);
  EXPECT_DOUBLE_EQ(out(1), -1.0);
  EXPECT_DOUBLE_EQ(out(2), -3.0);
  EXPECT_THROW(ApplyWeighting(y, Eigen::VectorXd::Ones(2)), repmon::InputError);
}

}  // namespace
}  // namespace repmon::monitor
