// SPDX-License-Identifier: Apache-2.0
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
    missed_ = 0;
  }
  // The difference over the periods since the last sample (one, or more after
  // skip()), fed to the filter once per period: the exact discretisation for a
  // held input (the angle between is not known). With no gap, n = 1 and h_ * 1.0
  // is h_ exactly: the same bits as a plain backward difference.
  double update(double q) noexcept {
    const uint32_t n = missed_ + 1;
    missed_ = 0;
    const double raw = (q - q_prev_) / (h_ * static_cast<double>(n));
    q_prev_ = q;
    for (uint32_t i = 0; i < n; ++i) v_ += alpha_ * (raw - v_);
    return v_;
  }
  // `periods` samples were missed: the next update spans periods + 1 periods.
  void skip(uint32_t periods) noexcept { missed_ += periods; }
  double value() const noexcept { return v_; }

 private:
  double alpha_ = 1.0, h_ = 1e-3, q_prev_ = 0.0, v_ = 0.0;
  uint32_t missed_ = 0;  // samples missed since the last update (skip())
};

}  // namespace mrm::control
