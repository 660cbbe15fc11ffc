#pragma once
// Seeded random streams. Each execution owns its generators, derived from its seed and a stream
// id, so that no two phenomena share a stream and results do not depend on thread or order.

#include <bit>
#include <cmath>
#include <cstdint>

namespace repmon {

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
  static constexpr int kZigguratLayers = 256;

  explicit RandomStream(std::uint64_t seed);

  std::uint64_t NextBits() {
    const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = std::rotl(s_[3], 45);
    return result;
  }

  /// In [0, 1).
  double Uniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }
  /// Uniform in 0 .. n - 1 from one draw's top 32 bits, by multiplication (Lemire's method
  /// without its rejection step: a bias below n / 2^32, immaterial for the pool sizes drawn).
  std::uint32_t UniformBelow(std::uint32_t n) {
    return static_cast<std::uint32_t>(((NextBits() >> 32) * n) >> 32);
  }

  /// Standard normal. The common case is inline (an execution draws six per controller sample);
  /// the tail and the wedges are not.
  double Normal() {
    const std::uint64_t bits = NextBits();
    const double z = SignedUnit(bits) * layer_x_[Layer(bits)];
    if (std::abs(z) < layer_x_[Layer(bits) + 1]) return z;  // under f: about 99 %
    return NormalOutsideBox(bits);
  }

 private:
  // One 64-bit draw: its low 8 bits pick the layer, its high 53 a signed position in (-1, 1).
  static int Layer(std::uint64_t bits) { return static_cast<int>(bits & (kZigguratLayers - 1)); }
  static double SignedUnit(std::uint64_t bits) {
    return static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;
  }
  double NormalOutsideBox(std::uint64_t bits);

  const double* layer_x_;  // the ziggurat's x_0 .. x_256, shared by every stream
  std::uint64_t s_[4];
};

}  // namespace repmon
