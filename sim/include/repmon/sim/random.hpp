#pragma once
// Seeded random streams. Each execution owns its generators, derived from its seed and a stream
// id, so that no two phenomena share a stream and results do not depend on thread or order.

#include <cstdint>

namespace repmon::sim {

/// SplitMix64: mixes a seed into well-spread 64-bit values; also seeds the generator below.
std::uint64_t SplitMix64(std::uint64_t& state);

/// Seed of stream `stream` of the run seeded `seed` (e.g. case seed from master seed and index).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

/// xoshiro256** (Blackman and Vigna): a small, fast generator with a fixed, portable output
/// sequence. Normal deviates by Marsaglia and Tsang's ziggurat (256 layers): one 64-bit draw and
/// a comparison for about 99 % of them, against two uniforms, a log and a square root per pair
/// for the polar method used until 2026-12-18.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);
  std::uint64_t NextBits();
  double Uniform();  ///< in [0, 1)
  double Normal();   ///< standard normal

 private:
  std::uint64_t s_[4];
};

}  // namespace repmon::sim
