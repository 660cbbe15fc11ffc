// The portable exp and sin/cos against glibc's (correctly rounded to within an ulp on these
// ranges) over many arguments, at the edges of their ranges, and at the points where an argument
// reduction goes wrong first: near multiples of pi/2 and at the quadrant boundaries.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "repmon/sim/portable_math.hpp"

namespace repmon::sim {
namespace {

// |a - b| in units of b's last place.
double UlpDistance(double a, double b) {
  const double ulp =
      std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / ulp;
}

TEST(PortableExp, WithinTwoUlpOfLibmOverItsRange) {
  std::mt19937_64 generator(16);
  std::uniform_real_distribution<double> wide(-708.0, 709.0);
  std::uniform_real_distribution<double> narrow(-3.0, 3.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 == 0 ? wide(generator) : narrow(generator);
    worst = std::max(worst, UlpDistance(PortableExp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 2.0);
}

TEST(PortableExp, ExactAndLimitingValues) {
  EXPECT_EQ(PortableExp(0.0), 1.0);
  EXPECT_EQ(PortableExp(-708.5), 0.0);
  EXPECT_EQ(PortableExp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(PortableExp(1000.0), PortableExp(709.0));
  EXPECT_TRUE(std::isnan(PortableExp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_LE(UlpDistance(PortableExp(-708.0), std::exp(-708.0)), 2.0);
  EXPECT_LE(UlpDistance(PortableExp(709.0), std::exp(709.0)), 2.0);
  // Powers of e at integers, where the reduction's n changes by one near x = k ln 2.
  for (int k = -1000; k <= 1000; ++k) {
    const double x = k * std::log(2.0);
    EXPECT_LE(UlpDistance(PortableExp(x), std::exp(x)), 2.0) << x;
  }
}

// The sin/cos bound: the spacing of the doubles just above 1 (2.2e-16), absolute.
constexpr double kOneUlpOfOne = std::numeric_limits<double>::epsilon();

void ExpectSinCosNear(double x, double tolerance) {
  const SinCosValue v = PortableSinCos(x);
  EXPECT_NEAR(v.sin, std::sin(x), tolerance) << x;
  EXPECT_NEAR(v.cos, std::cos(x), tolerance) << x;
}

TEST(PortableSinCos, WithinOneUlpOfOneOfLibmUpToTheLimit) {
  std::mt19937_64 generator(16);
  std::uniform_real_distribution<double> angles(-20.0, 20.0);
  std::uniform_real_distribution<double> motor_angles(-kPortableAngleLimit, kPortableAngleLimit);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k % 2 == 0 ? angles(generator) : motor_angles(generator);
    const SinCosValue v = PortableSinCos(x);
    worst = std::max({worst, std::abs(v.sin - std::sin(x)), std::abs(v.cos - std::cos(x))});
  }
  EXPECT_LE(worst, kOneUlpOfOne);
}

TEST(PortableSinCos, AtQuadrantBoundariesAndMultiplesOfHalfPi) {
  EXPECT_EQ(PortableSinCos(0.0).sin, 0.0);
  EXPECT_EQ(PortableSinCos(0.0).cos, 1.0);
  for (int n = -4000; n <= 4000; ++n) {
    const double multiple = n * (M_PI / 2.0);
    const double boundary = (n + 0.5) * (M_PI / 2.0);
    for (double x : {multiple, std::nextafter(multiple, 1e9), std::nextafter(multiple, -1e9),
                     boundary, std::nextafter(boundary, 1e9), std::nextafter(boundary, -1e9)}) {
      ExpectSinCosNear(x, kOneUlpOfOne);
    }
  }
}

TEST(PortableSinCos, BeyondTheLimitFallsBackToLibm) {
  for (double x : {kPortableAngleLimit * 1.5, -1e12, 1e300}) {
    EXPECT_EQ(PortableSinCos(x).sin, std::sin(x));
    EXPECT_EQ(PortableSinCos(x).cos, std::cos(x));
  }
  EXPECT_TRUE(std::isnan(PortableSinCos(std::numeric_limits<double>::quiet_NaN()).sin));
  EXPECT_TRUE(std::isnan(PortableSinCos(std::numeric_limits<double>::infinity()).cos));
}

}  // namespace
}  // namespace repmon::sim
