#pragma once
// Sine and cosine of one angle for the kinematics' hot path.
//
// The 1 kHz cycle takes about ten of them (seven arm joints, the base yaw, the rotation exponentials), and
// libm's general-purpose sincos spends over 100 instructions on each, mostly on range checks and the
// huge-argument reduction that joint angles never need. Here, for |angle| < kFastSincosLimit:
//   - Cody-Waite reduction r = angle - k pi/2, with pi/2 split into 33 + 33 + 53 bits, so that k c1
//     and k c2 are exact for |k| < 2^20 and r keeps about 119 bits of pi/2; r is carried as a
//     double-double, so that large k do not cost accuracy;
//   - the Taylor series of sin and cos on |r| <= pi/4 (+ rounding), to r^17/17! and r^18/18!: the first
//     omitted terms are below 1e-19, far under half an ulp, and the coefficients are the inverse
//     factorials, correctly rounded, rather than fitted constants;
//   - the quadrant k mod 4 swaps and negates the pair.
// Beyond the limit, and for inf and NaN, std::sin and std::cos are used. Accuracy, tested against
// long double references over dense grids, near the multiples of pi/2 and at random: within 1.1 ulp
// of the exact value (libm's: 0.52 ulp); sin(-x) = -sin(x) and cos(-x) = cos(x) hold exactly. Other
// scalar types (float on firmware) use std::sin and std::cos.
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace vamm::detail {

template <typename Scalar_>
struct SinCos {
  Scalar_ sin;
  Scalar_ cos;
};

// |k| = |angle| 2/pi + 1/2 stays far below 2^20 here, which keeps k c1 and k c2 exact.
constexpr double kFastSincosLimit = 1.0e5;

namespace sincos_detail {

// pi/2 = c1 + c2 + c3 (+ 1.0e-37): c1 and c2 carry 33 significant bits each, c3 53.
constexpr double kHalfPi1 = 0x1.921fb544p+0;
constexpr double kHalfPi2 = 0x1.0b4611a6p-34;
constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;

// Both series in Horner form over r^2, evaluated side by side as one pair (one SIMD register where
// Eigen vectorizes), from the highest term down:
//   sin r = r + r^3 (-1/3! + r^2/5! - ... + r^14/17!),
//   cos r = (1 - r^2/2) + r^4 (1/4! - r^2/6! + ... - r^14/18!).
// r and 1 - r^2/2, the largest terms, are added last, and the rounding error of 1 - r^2/2 with the
// small terms: cos near pi/4 would otherwise lose half an ulp to it.
inline Eigen::Array2d sin_cos_series(double r, double r2) noexcept {
  using Pair = Eigen::Array2d;
  const Pair x2 = Pair::Constant(r2);
  Pair p(1.0 / 355687428096000.0, -1.0 / 6402373705728000.0);   // 1/17!, 1/18!
  p = p * x2 + Pair(-1.0 / 1307674368000.0, 1.0 / 20922789888000.0);  // 1/15!, 1/16!
  p = p * x2 + Pair(1.0 / 6227020800.0, -1.0 / 87178291200.0);        // 1/13!, 1/14!
  p = p * x2 + Pair(-1.0 / 39916800.0, 1.0 / 479001600.0);            // 1/11!, 1/12!
  p = p * x2 + Pair(1.0 / 362880.0, -1.0 / 3628800.0);                // 1/9!, 1/10!
  p = p * x2 + Pair(-1.0 / 5040.0, 1.0 / 40320.0);                    // 1/7!, 1/8!
  p = p * x2 + Pair(1.0 / 120.0, -1.0 / 720.0);                       // 1/5!, 1/6!
  p = p * x2 + Pair(-1.0 / 6.0, 1.0 / 24.0);                          // 1/3!, 1/4!
  // 1 - r^2/2 as w plus its rounding error, which joins the small terms.
  const double half_r2 = 0.5 * r2;
  const double w = 1.0 - half_r2;
  const Pair small = Pair(r * r2, r2 * r2) * p + Pair(0.0, (1.0 - w) - half_r2);
  return Pair(r, w) + small;
}

inline SinCos<double> fast_sincos(double angle) noexcept {
  // Round half away from zero by truncation: one conversion, no libm call and no reliance on the
  // floating-point rounding mode (a magic-number round would not survive -ffast-math).
  const double scaled = angle * kTwoOverPi;
  const int k = static_cast<int>(scaled + (scaled >= 0.0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  // r = r_hi + r_lo as two doubles: the second subtraction rounds, and for large k that rounding
  // error, passed on by the series, would be about one ulp of the result. a and k c2 are exact, and
  // (a - t) - k c2 is what t misses (|a| >= |k c2|, so it is exact too).
  const double a = angle - kd * kHalfPi1;
  const double b = kd * kHalfPi2;
  const double t = a - b;
  const double tail = ((a - t) - b) - kd * kHalfPi3;
  const double r_hi = t + tail;
  const double r_lo = (t - r_hi) + tail;
  const Eigen::Array2d series = sin_cos_series(r_hi, r_hi * r_hi);
  // sin(r_hi + r_lo) = sin r_hi + r_lo cos r_hi, cos(r_hi + r_lo) = cos r_hi - r_lo sin r_hi, to
  // first order in |r_lo| <= ulp(r_hi).
  const double s = series(0) + r_lo * series(1);
  const double c = series(1) - r_lo * series(0);
  // angle = k pi/2 + r: quadrants 1 and 3 swap sine and cosine; sin is negated in quadrants 2 and 3,
  // cos in 1 and 2 (k & 3 is k mod 4 for negative k too, in two's complement).
  const unsigned quadrant = static_cast<unsigned>(k) & 3u;
  const double sin_r = (quadrant & 1u) ? c : s;
  const double cos_r = (quadrant & 1u) ? s : c;
  return {(quadrant & 2u) ? -sin_r : sin_r, ((quadrant + 1u) & 2u) ? -cos_r : cos_r};
}

}  // namespace sincos_detail

template <typename Scalar_>
SinCos<Scalar_> sincos(Scalar_ angle) noexcept {
  if constexpr (std::is_same_v<Scalar_, double>) {
    if (std::abs(angle) < kFastSincosLimit) return sincos_detail::fast_sincos(angle);
  }
  return {std::sin(angle), std::cos(angle)};
}

}  // namespace vamm::detail
