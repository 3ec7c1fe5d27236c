// SPDX-License-Identifier: Apache-2.0
// The friction-scale observer beside the ESO (docs/control-law.md, step 9):
// one bounded online estimate, the factor by which the joint's true friction
// differs from its estimates (b_f, f_c, f_s together: a cold or a warm
// harmonic drive). The rotor's model in the ESO is exact but for the
// friction, so its lumped disturbance is x3 = b0 (f_hat - f) (docs/loop-
// analysis.md, "Friction that drifts"); with f_hat = scale * f_model and the
// true f ~ lambda * f_model that is b0 (scale - lambda) f_model, and the
// normalised gradient step below drives scale to lambda at rate `gain` while
// |f_model| is above `floor`, projected onto [lo, hi].
// HARD-REAL-TIME: nothing here allocates or throws.
#pragma once

namespace mrm::control {

class FrictionScaleObserver {
 public:
  void configure(double gain_per_s, double lo, double hi, double floor_nm, double band) noexcept {
    gain_ = gain_per_s;
    band_ = band;
    lo_ = lo;
    hi_ = hi;
    floor_sq_ = floor_nm * floor_nm;
    reset();
  }
  void reset() noexcept { scale_ = (lo_ <= 1.0 && 1.0 <= hi_) ? 1.0 : lo_; }
  // HARD-REAL-TIME. x3: the ESO's disturbance estimate [rad/s^2] after this
  // step; b0 = 1 / (Im gamma); f_model: the friction model at scale 1 that
  // this step fed forward (times scale()) [Nm]; h: the period [s].
  void update(double x3, double b0, double f_model, double h) noexcept {
    const double error_nm = x3 / b0;  // f_hat - f
    const double next = scale_ - h * gain_ * error_nm * f_model / (f_model * f_model + floor_sq_);
    scale_ = (next < lo_) ? lo_ : ((next > hi_) ? hi_ : next);
  }
  double scale() const noexcept { return scale_; }
  // The factor the law applies: 1 while the estimate is within `band` of 1
  // (what the estimates vouch for and the loop analysis covers), the
  // estimate itself beyond 2 band, blended in between (continuous).
  double applied() const noexcept { return applied_of(scale_, band_); }
  static double applied_of(double scale, double band) noexcept {
    const double d = scale - 1.0, a = (d < 0.0) ? -d : d;
    if (a <= band) return 1.0;
    if (a >= 2.0 * band) return scale;
    return 1.0 + d * (a - band) / band;
  }
  double lower() const noexcept { return lo_; }
  double upper() const noexcept { return hi_; }

 private:
  double gain_ = 0.0, lo_ = 1.0, hi_ = 1.0, floor_sq_ = 1.0, band_ = 0.0;
  double scale_ = 1.0;
};

}  // namespace mrm::control
