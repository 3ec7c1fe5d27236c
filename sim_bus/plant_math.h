// SPDX-License-Identifier: Apache-2.0
// The plant's elementary functions: plain IEEE arithmetic (Cody-Waite
// reduction and fdlibm's kernel polynomials), so the same inputs give the same
// bits on every machine, at about a third of libm's cost. Accurate to about 1
// ulp (tanh: to 1 ulp of 1 near zero as well, via expm1). Arguments outside the
// plant's range (|x| > 700 for exp, |x| > 100 for sin/cos) go to libm.
// The kernels are the firmware's (firmware/control/elementary.h). Inline: the
// range check costs less than a call in the friction's inner loop.
#pragma once

#include <cmath>

#include "firmware/control/elementary.h"

namespace mrm::sim::plant_math {

inline double exp(double x) {
  if (!(std::fabs(x) <= 700.0)) return std::exp(x);
  return control::elementary::exp(x);
}

inline double expm1(double x) {
  if (!(std::fabs(x) <= 700.0)) return std::expm1(x);
  return control::elementary::expm1(x);
}

inline double tanh(double x) {
  const double a = std::fabs(x);
  if (!(a < 22.0)) return a == a ? std::copysign(1.0, x) : x;  // tanh(22) == 1 in double
  const double t = plant_math::expm1(2.0 * a);
  return std::copysign(t / (t + 2.0), x);
}

inline void sincos(double x, double* s, double* c) {
  if (!(std::fabs(x) <= 100.0)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  control::elementary::sincos(x, s, c);
}

inline double sin(double x) {
  if (!(std::fabs(x) <= 100.0)) return std::sin(x);
  return control::elementary::sin(x);
}

}  // namespace mrm::sim::plant_math
