// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/elementary.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace mrm::control::elementary {

namespace {

constexpr double kRound = 0x1.8p52;  // (x + kRound) - kRound: x rounded to an integer
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 bits: k * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2Hi = 1.57079632673412561417e+00;  // 33 bits: k * kPio2Hi is exact
constexpr double kPio2Lo = 6.07710050650619224932e-11;
constexpr double kTwoPi = 6.28318530717958647692e+00;
constexpr double kTwoReduceMax = 823549.6;  // 2^19 pi/2: k < 2^20 keeps k * kPio2Hi exact
constexpr double kInf = std::numeric_limits<double>::infinity();

uint64_t bits_of(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

double from_bits(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

double pow2(int64_t k) { return from_bits(static_cast<uint64_t>(k + 1023) << 52); }  // normal 2^k

// expm1(r) for |r| <= ln2/2: Taylor series to r^13 (truncation < 2e-17 relative).
double expm1_kernel(double r) {
  double q = 1.0 / 6227020800.0;
  q = q * r + 1.0 / 479001600.0;
  q = q * r + 1.0 / 39916800.0;
  q = q * r + 1.0 / 3628800.0;
  q = q * r + 1.0 / 362880.0;
  q = q * r + 1.0 / 40320.0;
  q = q * r + 1.0 / 5040.0;
  q = q * r + 1.0 / 720.0;
  q = q * r + 1.0 / 120.0;
  q = q * r + 1.0 / 24.0;
  q = q * r + 1.0 / 6.0;
  q = q * r + 0.5;
  return r + r * r * q;
}

// fdlibm's __kernel_sin / __kernel_cos on |r| <= pi/4 (error < 1 ulp).
double sin_kernel(double r) {
  const double z = r * r, v = z * r;
  const double p = 8.33333333332248946124e-03 +
                   z * (-1.98412698298579493134e-04 +
                        z * (2.75573137070700676789e-06 +
                             z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
  return r + v * (-1.66666666666666324348e-01 + z * p);
}

double cos_kernel(double r) {
  const double z = r * r, w2 = z * z;
  const double p = z * (4.16666666666666019037e-02 +
                        z * (-1.38888888888741095749e-03 + z * 2.48015872894767294178e-05)) +
                   w2 * w2 *
                       (-2.75573143513906633035e-07 +
                        z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11));
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + z * p);
}

// x = k pi/2 + r, |r| <= pi/4. Beyond 2^19 pi/2 the exact remainder by the
// double 2 pi comes first (fmod is exact in every IEEE libm, so the same bits
// everywhere): its error there is below the ulp of x itself.
double reduce_pio2(double x, int* quadrant) {
  if (!(std::fabs(x) <= kTwoReduceMax)) x = std::fmod(x, kTwoPi);
  const double k = (x * kTwoOverPi + kRound) - kRound;
  *quadrant = static_cast<int>(static_cast<int64_t>(k) & 3);
  return (x - k * kPio2Hi) - k * kPio2Lo;
}

}  // namespace

double exp(double x) noexcept {
  if (x != x) return x;
  if (x > 709.782712893384) return kInf;
  if (x < -745.1332191019412) return 0.0;
  const double k = (x * kInvLn2 + kRound) - kRound;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  const int64_t ki = static_cast<int64_t>(k);
  if (ki > 1023) {  // 2^k itself overflows: scale in two steps
    const double s = pow2(ki - 1);
    return 2.0 * (s + s * expm1_kernel(r));
  }
  if (ki < -1022) {  // subnormal result: scale up, round once into the subnormals
    const double s = pow2(ki + 1000);
    return (s + s * expm1_kernel(r)) * pow2(-1000);
  }
  const double scale = pow2(ki);
  return scale + scale * expm1_kernel(r);
}

double expm1(double x) noexcept {
  if (std::fabs(x) <= 0.34657359027997264) return expm1_kernel(x);
  if (x != x) return x;
  if (x < -40.0) return -1.0;  // e^x < 2^-57: -1 in double
  if (x > 709.0) return exp(x);
  const double k = (x * kInvLn2 + kRound) - kRound;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  const double scale = pow2(static_cast<int64_t>(k));
  return (scale - 1.0) + scale * expm1_kernel(r);
}

// fdlibm's __ieee754_log (error < 1 ulp).
double log(double x) noexcept {
  constexpr double kTwo54 = 1.80143985094819840000e+16;
  constexpr double kLg1 = 6.666666666666735130e-01, kLg2 = 3.999999999940941908e-01,
                   kLg3 = 2.857142874366239149e-01, kLg4 = 2.222219843214978396e-01,
                   kLg5 = 1.818357216161805012e-01, kLg6 = 1.531383769920937332e-01,
                   kLg7 = 1.479819860511658591e-01;
  uint64_t b = bits_of(x);
  int32_t hx = static_cast<int32_t>(b >> 32);
  const uint32_t lx = static_cast<uint32_t>(b);
  int k = 0;
  if (hx < 0x00100000) {  // x < 2^-1022
    if (((hx & 0x7fffffff) | lx) == 0) return -kInf;
    if (hx < 0) return std::numeric_limits<double>::quiet_NaN();
    k -= 54;  // subnormal: scale up
    x *= kTwo54;
    b = bits_of(x);
    hx = static_cast<int32_t>(b >> 32);
  }
  if (hx >= 0x7ff00000) return x + x;
  k += (hx >> 20) - 1023;
  hx &= 0x000fffff;
  const int32_t i0 = (hx + 0x95f64) & 0x100000;
  // normalize x or x/2 into [sqrt(2)/2, sqrt(2))
  x = from_bits((static_cast<uint64_t>(static_cast<uint32_t>(hx | (i0 ^ 0x3ff00000))) << 32) |
                (b & 0xffffffffu));
  k += (i0 >> 20);
  const double f = x - 1.0;
  const double dk = static_cast<double>(k);
  if ((0x000fffff & (2 + hx)) < 3) {  // |f| < 2^-20
    if (f == 0.0) return k == 0 ? 0.0 : dk * kLn2Hi + dk * kLn2Lo;
    const double r = f * f * (0.5 - 0.33333333333333333 * f);
    return k == 0 ? f - r : dk * kLn2Hi - ((r - dk * kLn2Lo) - f);
  }
  const double s = f / (2.0 + f);
  const double z = s * s, w = z * z;
  const int32_t i = (hx - 0x6147a) | (0x6b851 - hx);
  const double t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const double t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  const double r = t2 + t1;
  if (i > 0) {
    const double hfsq = 0.5 * f * f;
    return k == 0 ? f - (hfsq - s * (hfsq + r))
                  : dk * kLn2Hi - ((hfsq - (s * (hfsq + r) + dk * kLn2Lo)) - f);
  }
  return k == 0 ? f - s * (f - r) : dk * kLn2Hi - ((s * (f - r) - dk * kLn2Lo) - f);
}

double pow(double x, double y) noexcept {
  if (x != x || y != y) return x + y;
  if (y == 0.0 || x == 1.0) return 1.0;
  if (x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return y > 0.0 ? 0.0 : kInf;
  if (x == kInf) return y > 0.0 ? kInf : 0.0;
  return exp(y * log(x));
}

void sincos(double x, double* s, double* c) noexcept {
  if (x - x != 0.0) {  // inf or NaN
    *s = *c = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  int quadrant;
  const double r = reduce_pio2(x, &quadrant);
  const double sr = sin_kernel(r), cr = cos_kernel(r);
  switch (quadrant) {
    case 0:
      *s = sr;
      *c = cr;
      return;
    case 1:
      *s = cr;
      *c = -sr;
      return;
    case 2:
      *s = -sr;
      *c = -cr;
      return;
    default:
      *s = -cr;
      *c = sr;
      return;
  }
}

double sin(double x) noexcept {
  if (x - x != 0.0) return std::numeric_limits<double>::quiet_NaN();
  int quadrant;
  const double r = reduce_pio2(x, &quadrant);
  switch (quadrant) {
    case 0:
      return sin_kernel(r);
    case 1:
      return cos_kernel(r);
    case 2:
      return -sin_kernel(r);
    default:
      return -cos_kernel(r);
  }
}

double cos(double x) noexcept {
  double s, c;
  sincos(x, &s, &c);
  return c;
}

}  // namespace mrm::control::elementary
