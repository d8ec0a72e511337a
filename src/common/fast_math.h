#pragma once
// sin, cos and tanh written branch-free in plain double arithmetic, so that loops over many
// robots that call them vectorise (glibc's versions are opaque calls that stop GCC from
// vectorising, and its vector variants need -ffast-math and differ between CPUs).
//
// Why not std::: the step loop spends most of its time in five sincos and two tanh per robot.
// These versions give the same result on every x86-64 machine (no FMA, no CPU dispatch), and
// they stay within a few units in the last place of the correctly rounded value (absolute
// error < 4e-16; tests/common/fast_math_test.cc). What still comes from libm, whose variant
// depends on the CPU, is the expressions' sin and cos (muParser) and the engines' own calls:
// docs/testing.md says what that does to a run's last bits.
//
// Range: SinCos is accurate for |x| < 6e6 (the simulator stops a run long before a heading
// gets there); NaN and ±inf give NaN.

#include <cstdint>
#include <cstring>

namespace formation {

namespace fast_math_internal {

// 1.5·2^52: adding and subtracting it rounds a double of magnitude < 2^51 to an integer.
constexpr double kRoundMagic = 6755399441055744.0;

inline double RoundToInteger(double x) { return (x + kRoundMagic) - kRoundMagic; }

}  // namespace fast_math_internal

// Polynomials are evaluated by Estrin's scheme rather than Horner's: the same operations
// regrouped into a shallow tree, so that one robot's evaluation does not wait on a chain of
// a dozen dependent multiply-adds (the step loop is latency-bound for small formations).

/// sin(x) and cos(x) at once. See the file comment for accuracy and range.
[[gnu::always_inline]] inline void SinCos(double x, double* sin_x, double* cos_x) {
  using fast_math_internal::RoundToInteger;
  // x = n·π/2 + r with |r| <= π/4. π/2 is split in three (Cody–Waite): the first two parts
  // have trailing zero bits, so n·kHalfPi1 and n·kHalfPi2 are exact for |n| < 2^21.
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kHalfPi1 = 0x1.921fb544p+0;
  constexpr double kHalfPi2 = 0x1.0b4611a6p-34;
  constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;
  const double n = RoundToInteger(x * kTwoOverPi);
  const double r = ((x - n * kHalfPi1) - n * kHalfPi2) - n * kHalfPi3;
  // Quadrant m = n mod 4 in {−2, −1, 0, 1, 2} (−2 and 2 are the same quadrant), found
  // without integer conversion so that it vectorises.
  const double m = n - 4.0 * RoundToInteger(0.25 * n);
  // Taylor series on [−π/4, π/4]; the first omitted terms are below 4e-17 of the result.
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r = r + r·z·(−1/3! + z/5! − z²/7! + ... + z⁷/17!)
  const double s01 = -1.0 / 6.0 + z * (1.0 / 120.0);
  const double s23 = -1.0 / 5040.0 + z * (1.0 / 362880.0);
  const double s45 = -1.0 / 39916800.0 + z * (1.0 / 6227020800.0);
  const double s67 = -1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0);
  const double sin_r = r + r * z * ((s01 + z2 * s23) + z4 * (s45 + z2 * s67));
  // cos r = 1 − z·(1/2! − z/4! + z²/6! − ... − z⁷/16!)
  const double c01 = 0.5 - z * (1.0 / 24.0);
  const double c23 = 1.0 / 720.0 - z * (1.0 / 40320.0);
  const double c45 = 1.0 / 3628800.0 - z * (1.0 / 479001600.0);
  const double c67 = 1.0 / 87178291200.0 - z * (1.0 / 20922789888000.0);
  const double cos_r = 1.0 - z * ((c01 + z2 * c23) + z4 * (c45 + z2 * c67));
  // sin x: quadrant 0 sin r, 1 cos r, 2 −sin r, 3 (m = −1) −cos r; cos x is sin x shifted.
  const bool odd = m == 1.0 || m == -1.0;
  const double sin_value = odd ? cos_r : sin_r;
  const double cos_value = odd ? sin_r : cos_r;
  *sin_x = (m == 0.0 || m == 1.0) ? sin_value : -sin_value;
  *cos_x = (m == 0.0 || m == -1.0) ? cos_value : -cos_value;
}

/// tanh(x), absolute error below 4e-16.
[[gnu::always_inline]] inline double Tanh(double x) {
  using fast_math_internal::kRoundMagic;
  using fast_math_internal::RoundToInteger;
  // tanh|x| = (1 − e)/(1 + e) with e = exp(−2|x|). Below −40 the exponential no longer
  // changes the double result (tanh(20) rounds to 1).
  const double magnitude = x < 0.0 ? -x : x;
  const double z = -2.0 * (magnitude > 20.0 ? 20.0 : magnitude);  // NaN stays NaN
  // exp(z) = 2^n · exp(r), |r| <= ln2/2, ln 2 split so that n·kLn2High is exact.
  constexpr double kInverseLn2 = 0x1.71547652b82fep+0;
  constexpr double kLn2High = 0x1.62e42fefa4p-1;
  constexpr double kLn2Low = -0x1.8432a1b0e2634p-43;
  const double n = RoundToInteger(z * kInverseLn2);
  const double r = (z - n * kLn2High) - n * kLn2Low;
  // Taylor to r^13: the first omitted term is below 3e-17 relative.
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double p01 = 1.0 + r;
  const double p23 = 0.5 + r * (1.0 / 6.0);
  const double p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
  const double p67 = 1.0 / 720.0 + r * (1.0 / 5040.0);
  const double p89 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
  const double p1011 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
  const double p1213 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const double p = (p01 + r2 * p23) + r4 * (p45 + r2 * p67) +
                   r8 * ((p89 + r2 * p1011) + r4 * p1213);
  // 2^n from its bits: n + kRoundMagic holds n in its low mantissa bits.
  // Unsigned: the arithmetic wraps instead of overflowing when n is garbage (a NaN input).
  std::uint64_t n_bits;
  const double shifted = n + kRoundMagic;
  std::memcpy(&n_bits, &shifted, sizeof(n_bits));
  std::uint64_t magic_bits;
  const double magic = kRoundMagic;
  std::memcpy(&magic_bits, &magic, sizeof(magic_bits));
  const std::uint64_t scale_bits = (n_bits - magic_bits + 1023) << 52;
  double scale;
  std::memcpy(&scale, &scale_bits, sizeof(scale));
  const double e = p * scale;
  const double t = (1.0 - e) / (1.0 + e);
  return x < 0.0 ? -t : t;
}

}  // namespace formation
