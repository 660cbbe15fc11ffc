#include "repmon/experiments/shortest_double.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace repmon::experiments {
namespace {

__extension__ using Uint128 = unsigned __int128;

/// 10^e to 126 bits, rounded up: high * 2^63 + low.
struct Pow10 {
  std::uint64_t high;
  std::uint64_t low;
};

/// 10^e for e = -292 ... 324: -k for the decimal exponent k of every finite double.
constexpr int kFirstPow10 = -292;
constexpr Pow10 kPow10[] = {
#include "shortest_double_pow10.inc"
};
static_assert(sizeof kPow10 / sizeof kPow10[0] == 324 - kFirstPow10 + 1);

// Logarithms in fixed point, exact over the exponents of doubles (a wrong one would give wrong
// digits: ShortestDouble.EqualsToCharsAtEveryBinaryExponent uses each exponent).
/// floor(log10(2^e)) for |e| <= 1100.
constexpr int FloorLog10Pow2(int e) {
  return static_cast<int>((std::int64_t{e} * 661'971'961'083) >> 41);
}
/// floor(log10(3/4 * 2^e)) for |e| <= 1100.
constexpr int FloorLog10ThreeQuartersPow2(int e) {
  return static_cast<int>((std::int64_t{e} * 661'971'961'083 - 274'743'187'321) >> 41);
}
/// floor(log2(10^e)) for |e| <= 350.
constexpr int FloorLog2Pow10(int e) {
  return static_cast<int>((std::int64_t{e} * 913'124'641'741) >> 38);
}

/// floor(g * x / 2^127), with its lowest bit set when the product is not a whole number: the
/// "round to odd" that keeps the comparisons below exact (the bits below 2^64 of low * x are
/// not needed for that, which the algorithm's proof shows).
std::uint64_t ScaleRoundToOdd(const Pow10& g, std::uint64_t x) {
  const Uint128 high = Uint128{g.high} * x;
  const auto low_top = static_cast<std::uint64_t>((Uint128{g.low} * x) >> 64);
  const std::uint64_t middle = (static_cast<std::uint64_t>(high) >> 1) + low_top;
  const std::uint64_t result = static_cast<std::uint64_t>(high >> 64) + (middle >> 63);
  constexpr std::uint64_t kBelow63 = (std::uint64_t{1} << 63) - 1;
  return result | ((middle & kBelow63) != 0 ? 1 : 0);
}

/// digits * 10^exponent.
struct Decimal {
  std::uint64_t digits;
  int exponent;
};

/// The shortest decimal in the rounding interval of the finite, non-zero double with these
/// fields, the closest to it of those (ties to an even last digit).
Decimal ShortestDecimal(std::uint64_t fraction, int biased_exponent) {
  constexpr std::uint64_t kHidden = std::uint64_t{1} << 52;
  const bool subnormal = biased_exponent == 0;
  const std::uint64_t c = subnormal ? fraction : fraction | kHidden;
  const int q = subnormal ? -1074 : biased_exponent - 1075;
  // The gap to the next smaller double is half the gap above at a power of two (except at the
  // smallest normal one, below which the subnormals keep the spacing).
  const bool regular = fraction != 0 || biased_exponent <= 1;
  const int k = regular ? FloorLog10Pow2(q) : FloorLog10ThreeQuartersPow2(q);
  const Pow10& g = kPow10[-k - kFirstPow10];
  // In units of 2^(q-2), the double is 4c and its interval [4c - 2, 4c + 2] (4c - 1 below a
  // power of two); scaled by 10^-k they become vb, vb_low and vb_high, still times 4.
  const int shift = q + FloorLog2Pow10(-k) + 2;
  const std::uint64_t four_c = c << 2;
  const std::uint64_t vb = ScaleRoundToOdd(g, four_c << shift);
  const std::uint64_t vb_low = ScaleRoundToOdd(g, (four_c - (regular ? 2 : 1)) << shift);
  const std::uint64_t vb_high = ScaleRoundToOdd(g, (four_c + 2) << shift);
  // An odd c leaves the interval's ends out (they round to the even neighbours).
  const std::uint64_t open = c & 1;
  const std::uint64_t s = vb >> 2;
  if (s >= 10) {
    // At most one multiple of 10 lies in the interval (10^(k+1) exceeds its width); if one
    // does, it is the shortest.
    const std::uint64_t down = s / 10 * 10;
    const std::uint64_t up = down + 10;
    const bool down_in = vb_low + open <= down << 2;
    const bool up_in = (up << 2) + open <= vb_high;
    if (down_in != up_in) return {down_in ? down : up, k};
  }
  const std::uint64_t t = s + 1;
  const bool s_in = vb_low + open <= s << 2;
  const bool t_in = (t << 2) + open <= vb_high;
  if (s_in != t_in) return {s_in ? s : t, k};
  // Both are in: the closer one, the even one on a tie.
  const auto above_midpoint = static_cast<std::int64_t>(vb - ((s + t) << 1));
  const bool take_s = above_midpoint < 0 || (above_midpoint == 0 && (s & 1) == 0);
  return {take_s ? s : t, k};
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/// The eight digits of n < 10^8, leading zeros included, as the characters of a little-endian
/// word (the first digit in the lowest byte): two chains of two divisions by constants, and a
/// word that is stored at once and looked at without reading it back from memory.
[[gnu::always_inline]] inline std::uint64_t EightDigits(std::uint32_t n) {
  const auto pair = [](std::uint32_t v) {
    std::uint16_t chars = 0;
    std::memcpy(&chars, kDigitPairs + 2 * v, 2);
    return std::uint64_t{chars};
  };
  const std::uint32_t high = n / 10000;
  const std::uint32_t low = n % 10000;
  return pair(high / 100) | pair(high % 100) << 16 | pair(low / 100) << 32 | pair(low % 100) << 48;
}

/// How many of a word's eight digits, counted from its last, are '0'.
int TrailingZeroDigits(std::uint64_t word) {
  static_assert(std::endian::native == std::endian::little, "the last digit is the top byte");
  const std::uint64_t differs = word ^ 0x3030303030303030u;
  return differs == 0 ? 8 : std::countl_zero(differs) / 8;
}

/// The digits of a decimal are kept right-aligned in kDigitsEnd characters, with room after
/// them for the fixed-size copies below to read.
constexpr int kDigitsEnd = 17;
constexpr int kDigitBuffer = kDigitsEnd + 24;

/// Writes the 17 digits of n < 10^17, leading zeros included, at `buffer`; returns how many of
/// them end it as zeros (at most 16, as n > 0).
int WriteSeventeenDigits(char* buffer, std::uint64_t n) {
  constexpr std::uint32_t kTen8 = 100'000'000;
  // One 64-bit division; the rest in 32 bits (n / 10^8 < 10^9).
  const auto upper = static_cast<std::uint32_t>(n / kTen8);
  const auto lower = static_cast<std::uint32_t>(n - std::uint64_t{upper} * kTen8);
  buffer[0] = static_cast<char>('0' + upper / kTen8);
  const std::uint64_t middle = EightDigits(upper % kTen8);
  const std::uint64_t last = EightDigits(lower);
  std::memcpy(buffer + 1, &middle, 8);
  std::memcpy(buffer + 9, &last, 8);
  const int zeros = TrailingZeroDigits(last);
  return zeros == 8 ? 8 + TrailingZeroDigits(middle) : zeros;
}

/// How many decimal digits n > 0 has.
int DigitCount(std::uint64_t n) {
  static constexpr std::uint64_t kPowers[] = {1,
                                              10,
                                              100,
                                              1'000,
                                              10'000,
                                              100'000,
                                              1'000'000,
                                              10'000'000,
                                              100'000'000,
                                              1'000'000'000,
                                              10'000'000'000,
                                              100'000'000'000,
                                              1'000'000'000'000,
                                              10'000'000'000'000,
                                              100'000'000'000'000,
                                              1'000'000'000'000'000,
                                              10'000'000'000'000'000,
                                              100'000'000'000'000'000};
  // 2^b <= n < 2^(b+1) puts n within one power of ten of 10^floor(log10 2^b).
  const int below = FloorLog10Pow2(63 - std::countl_zero(n));
  return below + 1 + (n >= kPowers[below + 1] ? 1 : 0);
}

/// digit_count digits at `digits` (with room to read 17 past them), times 10^exponent, in the
/// notation std::to_chars picks. The copies are of fixed size (inlined, unlike a call to
/// memcpy of a varying length); what they write beyond the text lies within the caller's room.
char* WriteNotation(char* out, const char* digits, int digit_count, int exponent) {
  const int n = digit_count;
  const int scientific_exponent = exponent + n - 1;
  const int magnitude = scientific_exponent < 0 ? -scientific_exponent : scientific_exponent;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + (magnitude >= 100 ? 3 : 2);
  const int fixed_length = exponent >= 0              ? n + exponent
                           : scientific_exponent >= 0 ? n + 1
                                                      : n + 1 - scientific_exponent;
  if (fixed_length <= scientific_length) {
    if (exponent >= 0) {  // an integer below 2^53: at most 16 characters
      std::memcpy(out, digits, 16);
      std::memset(out + n, '0', 16);
    } else if (scientific_exponent >= 0) {
      const int whole = scientific_exponent + 1;
      std::memcpy(out, digits, 16);
      out[whole] = '.';
      std::memcpy(out + whole + 1, digits + whole, 16);
    } else {  // fixed is chosen for at most four zeros after the point
      const int zeros = -scientific_exponent - 1;
      std::memcpy(out, "0.0000", 6);
      std::memcpy(out + 2 + zeros, digits, 17);
    }
    return out + fixed_length;
  }
  char* p = out;
  p[0] = digits[0];
  p[1] = '.';
  std::memcpy(p + 2, digits + 1, 16);
  p += n > 1 ? n + 1 : 1;
  *p++ = 'e';
  *p++ = scientific_exponent < 0 ? '-' : '+';
  if (magnitude >= 100) *p++ = static_cast<char>('0' + magnitude / 100);
  std::memcpy(p, kDigitPairs + 2 * (magnitude % 100), 2);
  return p + 2;
}

}  // namespace

char* WriteShortestDouble(char* out, double value) {
#ifdef REPMON_FORMAT_WITH_TO_CHARS
  // The side-by-side measurement's other build (REPMON_FORMAT_WITH_TO_CHARS, docs/performance.md).
  return std::to_chars(out, out + kShortestDoubleRoom, value).ptr;
#endif
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const auto biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  constexpr int kTwoTo53 = 1023 + 53;
  if (biased_exponent >= kTwoTo53) {
    return std::to_chars(out, out + kShortestDoubleRoom, value).ptr;
  }
  if ((bits >> 63) != 0) *out++ = '-';
  if (biased_exponent == 0 && fraction == 0) {
    *out++ = '0';
    return out;
  }
  const Decimal d = ShortestDecimal(fraction, biased_exponent);
  char digits[kDigitBuffer] = {};
  // Trailing zeros (a multiple of ten is often the shortest) move into the exponent.
  const int zeros = WriteSeventeenDigits(digits, d.digits);
  const int count = DigitCount(d.digits);
  return WriteNotation(out, digits + kDigitsEnd - count, count - zeros, d.exponent + zeros);
}

}  // namespace repmon::experiments
