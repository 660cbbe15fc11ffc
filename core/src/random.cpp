#include "repmon/random.hpp"

#include <cmath>

namespace repmon {

std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t state = seed ^ (0xd1b54a32d192ed03ULL * (stream + 1));
  SplitMix64(state);
  return SplitMix64(state);
}

namespace {

// Marsaglia and Tsang's ziggurat (J. Stat. Softw. 5(8), 2000) with 256 layers of equal area
// kLayerArea under f(x) = exp(-x^2 / 2): layer i >= 1 is the box [0, x_i] x [f(x_i), f(x_(i+1))],
// layer 0 the box [0, x_0] x [0, f(r)] with x_0 = kLayerArea / f(r), which stands for the strip
// under f up to r plus the tail beyond it. x_1 = r, x_256 = 0.
constexpr double kTailStart = 3.6541528853610088;
constexpr double kLayerArea = 0.00492867323399;

constexpr int kLayers = RandomStream::kZigguratLayers;

struct ZigguratTable {
  double x[kLayers + 1];
  double f[kLayers + 1];  // f(x_i)
};

double Density(double x) {
  return std::exp(-0.5 * x * x);
}

ZigguratTable MakeZigguratTable() {
  ZigguratTable t{};
  t.x[0] = kLayerArea / Density(kTailStart);
  t.x[1] = kTailStart;
  for (int i = 1; i < kLayers - 1; ++i) {
    t.x[i + 1] = std::sqrt(-2.0 * std::log(kLayerArea / t.x[i] + Density(t.x[i])));
  }
  t.x[kLayers] = 0.0;
  for (int i = 0; i <= kLayers; ++i) t.f[i] = Density(t.x[i]);
  return t;
}

const ZigguratTable& Ziggurat() {
  static const ZigguratTable table = MakeZigguratTable();
  return table;
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed) : layer_x_(Ziggurat().x) {
  std::uint64_t state = seed;
  for (auto& word : s_) word = SplitMix64(state);
}

// Normal() from a draw that missed the box under f: the tail or the wedge, then new draws until
// one is accepted, in the order the loop always drew them. (The first pass tests the box again,
// and the draw misses it again.)
double RandomStream::NormalOutsideBox(std::uint64_t bits) {
  const ZigguratTable& t = Ziggurat();
  for (;; bits = NextBits()) {
    const int i = Layer(bits);
    const double u = SignedUnit(bits);
    const double z = u * t.x[i];
    if (std::abs(z) < t.x[i + 1]) return z;  // inside the box that lies under f
    if (i == 0) {
      // The tail beyond r (Marsaglia 1964): r + a with a exponential, accepted with e^(-a^2/2).
      double a = 0.0;
      double b = 0.0;
      do {
        a = -std::log(1.0 - Uniform()) / kTailStart;
        b = -std::log(1.0 - Uniform());
      } while (b + b < a * a);
      return u < 0.0 ? -(kTailStart + a) : kTailStart + a;
    }
    // The wedge between the box under f and layer i's box: accept below f.
    const double y = t.f[i] + Uniform() * (t.f[i + 1] - t.f[i]);
    if (y < Density(z)) return z;
  }
}

}  // namespace repmon
