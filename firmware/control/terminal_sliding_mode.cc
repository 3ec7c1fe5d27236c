// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/terminal_sliding_mode.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::control {

// C1 blend: l1 e + l2 e|e| equals delta^r and has slope r delta^(r-1) at delta.
TerminalSlidingMode::TerminalSlidingMode(double r, double delta) noexcept
    : r_(r),
      delta_(delta),
      l1_((2.0 - r) * elementary::pow(delta, r - 1.0)),
      l2_((r - 1.0) * elementary::pow(delta, r - 2.0)) {}

// HARD-REAL-TIME.
TsmTerm TerminalSlidingMode::hrt_term(double e) const noexcept {
  const double a = std::fabs(e);
  if (a > delta_) {
    return {sig_pow(e, r_), r_ * elementary::pow(a, r_ - 1.0)};
  }
  return {l1_ * e + l2_ * e * a, l1_ + 2.0 * l2_ * a};
}

TsmTerm tsm_term(double e, double r, double delta) noexcept {
  return TerminalSlidingMode(r, delta).hrt_term(e);
}

}  // namespace mrm::control
