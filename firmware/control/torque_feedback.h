// SPDX-License-Identifier: Apache-2.0
// Joint-torque feedback split in two paths (a deviation from the paper's
// tau_f / gamma fed back whole; docs/loop-analysis.md):
//   tau_fb = alpha tau_s/gamma + (1 - alpha) LP(tau_s/gamma).
// Why: the sensor torque of sample k was produced by the command of sample
// k-1, and with a rigid sensor it reflects a share kappa = M/(M + Im gamma^2)
// of that command back (M: the link inertia the joint carries). Fed back
// whole, the command obeys tau(k) = kappa tau(k-1) + ..., a pole at kappa
// that nears 1 as the arm grows: the law tuned on a light arm oscillates on a
// heavy one. The direct share alpha keeps that pole at alpha kappa < alpha for
// every arm; the low-pass gives the rest back at low frequency so that static
// loads (gravity) are still fully fed back. The split needs no knowledge of M.
// HARD-REAL-TIME.
#pragma once

#include "firmware/control/math.h"

namespace mrm::control {

class TorqueFeedback {
 public:
  void configure(double direct_share, double lowpass_hz, double h) noexcept {
    alpha_ = direct_share;
    lp_a_ = first_order_lowpass_gain(lowpass_hz, h);
  }
  // Starts the low-pass at the first sample (motor side, Nm).
  void reset(double tau_sensed) noexcept { lp_ = tau_sensed; }
  // One sample of tau_s / gamma [Nm, motor side] -> the torque to feed back.
  // While `starting` the low-pass follows the sample at once (whole feedback):
  // a joint that starts at rest takes up its static load (gravity) within tens
  // of samples instead of over seconds. Outside the linear analysis; the
  // family sweep measures the start (docs/loop-analysis.md, the start rule).
  double update(double tau_sensed, bool starting = false) noexcept {
    lp_ += (starting ? 1.0 : lp_a_) * (tau_sensed - lp_);
    return alpha_ * tau_sensed + (1.0 - alpha_) * lp_;
  }

 private:
  double alpha_ = 1.0, lp_a_ = 1.0, lp_ = 0.0;
};

}  // namespace mrm::control
