// The random streams: SplitMix64 against its published first output, the first draws of a seed
// pinned (a change of generator changes every result and must be deliberate), and the order in
// which a joint pair is drawn fixed, so that every compiler gives the same noise.

#include <gtest/gtest.h>

#include "repmon/sim/disturbances.hpp"
#include "repmon/sim/random.hpp"

namespace repmon::sim {
namespace {

TEST(Random, SplitMix64MatchesTheReferenceImplementation) {
  // Vigna's splitmix64.c seeded with 0 first returns 0xe220a8397b1dcdaf.
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafULL);
}

TEST(Random, FirstDrawsOfASeedArePinned) {
  RandomStream stream(DeriveSeed(2012, 2));
  EXPECT_EQ(stream.Normal(), -1.0138947367323388);
  EXPECT_EQ(stream.Normal(), 1.2551251253632609);
  RandomStream uniform(1);
  EXPECT_EQ(uniform.Uniform(), 0.70292183315885048);
  EXPECT_EQ(uniform.Uniform(), 0.52043661993885693);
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
