// Backward difference of the encoder angle through a first-order low-pass
// (docs/control-law.md: "a velocity v: backward difference through a 100-200 Hz
// low-pass"). Discretised exactly for a held input: alpha = 1 - exp(-2 pi fc h).
// HARD-REAL-TIME.
#pragma once

#include "firmware/control/math.h"

namespace mrm::control {

class VelocityFilter {
 public:
  void configure(double cutoff_hz, double h) noexcept {
    alpha_ = first_order_lowpass_gain(cutoff_hz, h);
    h_ = h;
  }
  // Starts at angle q moving at v: the last angle is taken as q - v h, so that
  // the first difference agrees with v (else the first sample reads 0 rad/s
  // and kicks the law at start).
  void reset(double q, double v) noexcept {
    q_prev_ = q - v * h_;
    v_ = v;
  }
  double update(double q) noexcept {
    const double raw = (q - q_prev_) / h_;
    q_prev_ = q;
    v_ += alpha_ * (raw - v_);
    return v_;
  }
  double value() const noexcept { return v_; }

 private:
  double alpha_ = 1.0, h_ = 1e-3, q_prev_ = 0.0, v_ = 0.0;
};

}  // namespace mrm::control
