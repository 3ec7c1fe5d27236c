// SPDX-License-Identifier: Apache-2.0
// Scalar helpers of the control law. Header-only, constexpr where possible.
// HARD-REAL-TIME: everything here runs inside the control step.
#pragma once

#include <cmath>

#include "firmware/control/elementary.h"

namespace mrm::control {

// sgn(x): -1, 0 or +1 (the paper's sgn).
inline double sgn(double x) noexcept { return (x > 0.0) ? 1.0 : ((x < 0.0) ? -1.0 : 0.0); }

// sat(x) = x clipped to [-1, 1]: the boundary-layer replacement of sgn.
inline double sat(double x) noexcept { return (x > 1.0) ? 1.0 : ((x < -1.0) ? -1.0 : x); }

// clip(x, limit) = x clipped to [-limit, limit], limit >= 0.
inline double clip(double x, double limit) noexcept {
  return (x > limit) ? limit : ((x < -limit) ? -limit : x);
}

// sig(x)^a = sign(x) |x|^a, finite for every finite x and a > 0 (pow of a
// negative base with a fractional exponent is NaN in floating point).
inline double sig_pow(double x, double a) noexcept {
  return std::copysign(elementary::pow(std::fabs(x), a), x);
}

// The smoothing factor of a first-order low-pass at cutoff_hz, discretised
// exactly for a held input at period h: y += a (x - y), a = 1 - exp(-2 pi fc h).
inline double first_order_lowpass_gain(double cutoff_hz, double h) noexcept {
  return 1.0 - elementary::exp(-2.0 * 3.14159265358979323846 * cutoff_hz * h);
}

// a . b summed left to right, ((a0 b0 + a1 b1) + a2 b2) + a3 b3: Eigen's
// dot() sums in an order that depends on the target's SIMD width (SSE2 pairs
// on x86-64, scalar on a Cortex-M7), which changes the last bit.
template <typename A, typename B>
double dot4(const A& a, const B& b) noexcept {
  double s = a[0] * b[0];
  for (int i = 1; i < 4; ++i) s += a[i] * b[i];
  return s;
}

inline bool all_finite(const double* v, int n) noexcept {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace mrm::control
