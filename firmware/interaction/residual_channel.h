// SPDX-License-Identifier: Apache-2.0
// One channel of the contact monitor (contact_monitor.h): a low-pass, a
// second-order baseline tracker that takes up the motion's own torque, and
// the residual's scale in quiet cycles. Its threshold is the largest of a
// floor, sigma noise RMS and peak_gain times the envelope of the quiet
// residual's peaks: the motion's own torque that the baseline does not take
// up (the other joints' coupling on a chain, the friction misfit at a
// reversal) is not Gaussian, its peaks are many RMS. The envelope decays
// over peak_decay cycles and rises at most peak_rise per cycle once settled,
// so that a push's slow rise cannot carry it along.
// HARD-REAL-TIME: no heap, bounded work.
#pragma once

#include <cmath>

namespace mrm::interaction {

class ResidualChannel {
 public:
  // lp_a: low-pass coefficient; w: the baseline's corner [rad per cycle];
  // noise_a: the noise estimate's coefficient; floor [Nm]; sigma.
  void configure(double lp_a, double w, double noise_a, double floor, double sigma) noexcept {
    lp_a_ = lp_a;
    k1_ = 1.4142135623730951 * w;  // 2 zeta w, zeta = 1/sqrt(2)
    k2_ = w * w;
    noise_a_ = noise_a;
    floor_ = floor;
    sigma_ = sigma;
    reset();
  }
  void reset() noexcept {
    primed_ = false;
    lp_ = base_ = base_v_ = 0.0;
    mad_ = floor_ / (1.2533 * sigma_);
    peak_ = 0.0;
  }
  // The baseline starts again from where the signal is (the law's start is over).
  void restart() noexcept {
    base_ = lp_;
    base_v_ = 0.0;
  }
  // One cycle: returns the residual. Frozen: the baseline only goes on at its slope.
  double hrt_update(double c, bool frozen) noexcept {
    if (!primed_) {
      lp_ = base_ = c;
      primed_ = true;
    }
    lp_ += lp_a_ * (c - lp_);
    const double r = lp_ - base_;
    if (frozen) {
      base_ += base_v_;
    } else {
      base_ += base_v_ + k1_ * r;
      base_v_ += k2_ * r;
    }
    return r;
  }
  // The noise: the mean absolute residual of quiet cycles, a sample counting
  // at most twice the estimate (a contact's slow start cannot ratchet it up).
  void hrt_learn(double r) noexcept {
    double dev = std::fabs(r);
    if (dev > 2.0 * mad_) dev = 2.0 * mad_;
    mad_ += noise_a_ * (dev - mad_);
  }
  // The quiet peaks' envelope, times gain (the monitor's, alike for both
  // channels: kept there, the module's RAM is budgeted); `rise` (a share of
  // the floor per cycle) limits it once settled.
  void hrt_learn_peak(double r, double gain, double decay, double rise, bool settled) noexcept {
    const double a = gain * std::fabs(r), step = rise * floor_;
    peak_ *= decay;
    if (a > peak_) peak_ = settled && a > peak_ + step ? peak_ + step : a;
  }
  // Gaussian noise: RMS = 1.2533 MAD.
  double threshold() const noexcept {
    double t = sigma_ * 1.2533 * mad_;
    if (peak_ > t) t = peak_;
    return t > floor_ ? t : floor_;
  }

 private:
  double lp_a_ = 1.0, k1_ = 0.0, k2_ = 0.0, noise_a_ = 0.0, floor_ = 0.0, sigma_ = 1.0;
  bool primed_ = false;
  double lp_ = 0.0, base_ = 0.0, base_v_ = 0.0, mad_ = 0.0, peak_ = 0.0;
};

}  // namespace mrm::interaction
