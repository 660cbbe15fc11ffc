#pragma once
// exp and sin/cos for the plant's right-hand side, written with + - * / and bit operations only:
// inline, branch-free in the common range, and the same bits from every compiler and C library
// (repmon is built with -ffp-contract=off, so no compiler fuses a multiply-add where another does
// not). They replace libm in the fixed-step hot path, where glibc's sincos call was a
// quarter of an execution's time, and they give lanes of a batch the same numbers as one
// execution alone, whether or not the compiler vectorises the loop over lanes.
//
// Accuracy (tests/sim/portable_math_test.cpp compares against libm): PortableExp within 2 ulp
// relative on [-708, 709]; PortableSinCos within 2.2e-16 (an ulp of 1) absolute for |x| <=
// kPortableAngleLimit, and libm's sin and cos beyond it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace repmon::sim {

/// Largest |x| for which PortableSinCos reduces the argument itself (2^19 pi/2, where the
/// three-part Cody-Waite reduction stops being exact); larger angles go to libm.
inline constexpr double kPortableAngleLimit = 823549.6640625;

namespace portable_detail {

[[gnu::always_inline]] inline std::uint64_t Bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

[[gnu::always_inline]] inline double FromBits(std::uint64_t b) {
  double x = 0.0;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// Adding and subtracting 1.5 * 2^52 rounds a double of magnitude below 2^51 to the nearest integer
// (ties to even) and leaves that integer, in two's complement, in the low bits of the sum.
inline constexpr double kRoundingShift = 0x1.8p52;

}  // namespace portable_detail

/// e^x. Arguments below -708 give 0 (e^-708 is 3e-308, the edge of the normal doubles), above 709
/// give e^709; NaN gives NaN.
[[gnu::always_inline]] inline double PortableExp(double x) {
  using namespace portable_detail;
  constexpr double kLog2e = 1.4426950408889634074;
  // ln 2 in two parts; the first has 32 significant bits, so n * kLn2High is exact for |n| < 2^21.
  constexpr double kLn2High = 6.93147180369123816490e-01;
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  const bool underflow = x < -708.0;
  const double clamped = std::min(std::max(x, -708.0), 709.0);  // NaN stays NaN
  const double shifted = clamped * kLog2e + kRoundingShift;
  const double n = shifted - kRoundingShift;
  const double r = (clamped - n * kLn2High) - n * kLn2Low;  // |r| <= ln2 / 2 (plus an ulp)
  // e^r by its Taylor series to degree 13 (the remainder is below 4e-18 for |r| <= 0.347), summed
  // by Estrin's scheme: four dependent multiply-adds instead of Horner's thirteen, which is what
  // one execution's right-hand side waits on.
  const double r2 = r * r;
  const double r4 = r2 * r2;
  const double r8 = r4 * r4;
  const double q0 = 1.0 + r;
  const double q1 = 1.0 / 2.0 + r * (1.0 / 6.0);
  const double q2 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const double q3 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const double q4 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const double q5 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const double q6 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double p = ((q0 + r2 * q1) + r4 * (q2 + r2 * q3)) + r8 * ((q4 + r2 * q5) + r4 * q6);
  // 2^n from n's bits: n is in [-1022, 1023], so n + 1023 is a valid biased exponent.
  const std::uint64_t exponent = (Bits(shifted) + 1023U) << 52;
  const double result = p * FromBits(exponent);
  return underflow ? 0.0 : result;
}

struct SinCosValue {
  double sin;
  double cos;
};

/// sin x and cos x for |x| <= kPortableAngleLimit; other arguments give finite nonsense or NaN
/// (without undefined behaviour), so that a loop over lanes can run it on every lane and let
/// PortableSinCos's test pick libm for the rare lane beyond the limit.
[[gnu::always_inline]] inline SinCosValue ReducedSinCos(double x) {
  using namespace portable_detail;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  // pi/2 in three parts of 33 bits each (fdlibm's pio2_1, pio2_2, pio2_3): n times each is exact
  // for |n| < 2^20.
  constexpr double kPio2First = 1.57079632673412561417e+00;
  constexpr double kPio2Second = 6.07710050630396597660e-11;
  constexpr double kPio2Third = 2.02226624871116645580e-21;
  constexpr double kPio2Rest = 8.47842766036889956997e-32;
  const double shifted = x * kTwoOverPi + kRoundingShift;
  const double n = shifted - kRoundingShift;
  const double r = (((x - n * kPio2First) - n * kPio2Second) - n * kPio2Third) - n * kPio2Rest;
  const double z = r * r;
  const double z2 = z * z;
  const double z4 = z2 * z2;
  // fdlibm's kernel polynomials on [-pi/4, pi/4] (error below 2^-58 of the result), in z = r^2 by
  // Estrin's scheme.
  const double s = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03) +
                   z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06) +
                   z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
  const double sin_r = r + r * z * s;
  const double c = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03) +
                   z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07) +
                   z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);
  const double cos_r = 1.0 - 0.5 * z + z * z * c;
  // The quadrant n mod 4 from the shifted sum's low bits: x = r + n pi/2.
  // Odd quadrants swap sin and cos; quadrants 2 and 3 negate sin, 1 and 2 cos. In bit operations
  // only, so that a loop over lanes has no branch to keep it from vectorising.
  const std::uint64_t quadrant = Bits(shifted);
  const std::uint64_t swap = 0U - (quadrant & 1U);  // all ones in odd quadrants
  const std::uint64_t sin_bits = (Bits(cos_r) & swap) | (Bits(sin_r) & ~swap);
  const std::uint64_t cos_bits = (Bits(sin_r) & swap) | (Bits(cos_r) & ~swap);
  const std::uint64_t sin_sign = (quadrant & 2U) << 62;
  const std::uint64_t cos_sign = ((quadrant ^ (quadrant >> 1)) & 1U) << 63;
  return {FromBits(sin_bits ^ sin_sign), FromBits(cos_bits ^ cos_sign)};
}

/// sin x and cos x together.
inline SinCosValue PortableSinCos(double x) {
  if (!(std::abs(x) <= kPortableAngleLimit)) return {std::sin(x), std::cos(x)};
  return ReducedSinCos(x);
}

}  // namespace repmon::sim
