// The random streams: SplitMix64 against its published first output, the first draws of a seed
// pinned (a change of generator changes every result and must be deliberate), and the order in
// which a joint pair is drawn fixed, so that every compiler gives the same noise.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "repmon/sim/disturbances.hpp"
#include "repmon/random.hpp"

namespace repmon::sim {
namespace {

TEST(Random, SplitMix64MatchesTheReferenceImplementation) {
  // Vigna's splitmix64.c seeded with 0 first returns 0xe220a8397b1dcdaf.
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafULL);
}

TEST(Random, FirstDrawsOfASeedArePinned) {
  RandomStream stream(DeriveSeed(2012, 2));  // the ziggurat's (the polar method's until 2026-12-18)
  EXPECT_EQ(stream.Normal(), -0.38313055162279691);
  EXPECT_EQ(stream.Normal(), 0.57393422602449629);
  RandomStream uniform(1);
  EXPECT_EQ(uniform.Uniform(), 0.70292183315885048);
  EXPECT_EQ(uniform.Uniform(), 0.52043661993885693);
}

// The ziggurat's deviates against the standard normal's closed forms: the moments, the
// Kolmogorov-Smirnov distance to Phi (erfc), and how often the tail beyond r and the wedges
// (the two rare branches) are reached, each within bounds a correct generator exceeds with
// probability far below 1e-3 at this seed-fixed sample size.
TEST(Random, NormalDeviatesFollowTheStandardNormal) {
  constexpr int n = 1000000;
  RandomStream stream(DeriveSeed(16, 1));
  std::vector<double> z(n);
  for (double& v : z) v = stream.Normal();
  double sum = 0.0, squares = 0.0, fourth = 0.0;
  long beyond_tail = 0, beyond_two = 0;
  for (double v : z) {
    sum += v;
    squares += v * v;
    fourth += v * v * v * v;
    beyond_tail += std::abs(v) > 3.6541528853610088 ? 1 : 0;
    beyond_two += std::abs(v) > 2.0 ? 1 : 0;
  }
  EXPECT_NEAR(sum / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(squares / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(fourth / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  // P(|Z| > r) = erfc(r / sqrt 2) = 2.58e-4 (the tail branch); P(|Z| > 2) = 0.0455 (wedges).
  const auto expect_frequency = [&](long count, double p) {
    EXPECT_NEAR(static_cast<double>(count) / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n));
  };
  expect_frequency(beyond_tail, std::erfc(3.6541528853610088 / std::sqrt(2.0)));
  expect_frequency(beyond_two, std::erfc(2.0 / std::sqrt(2.0)));
  std::sort(z.begin(), z.end());
  double ks = 0.0;
  for (int k = 0; k < n; ++k) {
    const double phi = 0.5 * std::erfc(-z[k] / std::sqrt(2.0));
    ks = std::max({ks, phi - static_cast<double>(k) / n, static_cast<double>(k + 1) / n - phi});
  }
  EXPECT_LT(ks, 1.95 / std::sqrt(n));  // the 0.1 % point of the KS distribution
}

TEST(Random, AJointPairDrawsJointTwoFirst) {
  DisturbanceParameters params;
  params.torque_noise = 0.5;
  DisturbanceGenerator generator(params, 2000.0, 2012);
  const Vector2 noise = generator.TorqueNoise();
  RandomStream stream(DeriveSeed(2012, 2));  // the torque-noise stream of seed 2012
  const double first = stream.Normal();
  const double second = stream.Normal();
  EXPECT_EQ(noise(1), 0.5 * first);
  EXPECT_EQ(noise(0), 0.5 * second);
}

}  // namespace
}  // namespace repmon::sim
