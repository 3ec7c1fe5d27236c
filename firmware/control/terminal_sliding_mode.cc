#include "firmware/control/terminal_sliding_mode.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::control {

TsmTerm tsm_term(double e, double r, double delta) noexcept {
  const double a = std::fabs(e);
  if (a > delta) {
    return {sig_pow(e, r), r * elementary::pow(a, r - 1.0)};
  }
  // C1 blend: l1 e + l2 e|e| equals delta^r and has slope r delta^(r-1) at delta.
  const double l1 = (2.0 - r) * elementary::pow(delta, r - 1.0);
  const double l2 = (r - 1.0) * elementary::pow(delta, r - 2.0);
  return {l1 * e + l2 * e * a, l1 + 2.0 * l2 * a};
}

}  // namespace mrm::control
