// SPDX-License-Identifier: Apache-2.0
#include "firmware/interaction/contact_monitor.h"

#include <cmath>

#include "firmware/control/elementary.h"

namespace mrm::interaction {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kSqrt2 = 1.4142135623730951;  // 2 zeta, zeta = 1/sqrt(2)
constexpr double kSignificant = 0.35;          // share of the episode's peak a lobe must reach
constexpr double kStartMarginS = 0.3;          // the torque feedback's hand-over settles

uint32_t cycles_of(double seconds, double h) noexcept {
  const double c = seconds / h;
  return c < 1.0 ? 1u : static_cast<uint32_t>(c + 0.5);
}
}  // namespace

void ContactMonitor::configure(const InteractionParams& ip,
                               const control::JointControlParams& cp) noexcept {
  h_ = cp.period_s;
  motor_to_link_ = cp.rotor_inertia_kgm2 * cp.gear_ratio * cp.gear_ratio;
  lp_a_ = -control::elementary::expm1(-kTwoPi * ip.residual_lowpass_hz * h_);
  const double w = kTwoPi * ip.baseline_hz * h_;  // per cycle
  base_k1_ = kSqrt2 * w;
  base_k2_ = w * w;
  noise_a_ = h_ / ip.noise_window_s;
  if (noise_a_ > 1.0) noise_a_ = 1.0;
  floor_nm_ = ip.onset_floor_frac * cp.gear_ratio * cp.tau_max_nm;
  sigma_ = ip.onset_sigma;
  release_ = ip.release_frac;
  // The law's own start (ESO ramp, the torque feedback taking up gravity) and
  // two time constants of the baseline pass before anything is a contact.
  settle_cycles_ =
      cycles_of(cp.eso_ramp_s + cp.torque_fb_start_s + 2.0 / (kTwoPi * ip.baseline_hz), h_);
  gap_cycles_ = cycles_of(ip.gap_s, h_);
  min_lobe_cycles_ = cycles_of(ip.min_lobe_s, h_);
  tap_max_cycles_ = cycles_of(ip.tap_max_s, h_);
  beat_pulses_ = static_cast<uint32_t>(ip.beat_min_pulses);
  reset();
}

void ContactMonitor::reset() noexcept {
  steps_ = 0;
  primed_ = false;
  lp_ = base_ = base_v_ = 0.0;
  noise_mad_ = floor_nm_ / (1.2533 * sigma_);
  lobe_sign_ = last_lobe_sign_ = 0;
  lobe_start_ = last_lobe_end_ = 0;
  candidate_ = long_lobe_ = false;
  alternations_ = 0;
  cand_onset_ = 0;
  cand_peak_ = 0.0;
  report_ = ContactReport{};
}

void ContactMonitor::hrt_classify() noexcept {
  if (long_lobe_ || alternations_ >= 2) {
    report_.klass = ContactClass::kHandshake;
  } else if (report_.pulses >= beat_pulses_) {
    report_.klass = ContactClass::kBeating;
  } else {
    report_.klass = ContactClass::kTap;
  }
}

void ContactMonitor::hrt_open_lobe(double r, uint32_t cycle) noexcept {
  report_.in_lobe = true;
  lobe_sign_ = r > 0.0 ? 1 : -1;
  lobe_start_ = cycle;
  lobe_peak_ = 0.0;
  if (!report_.active && !candidate_) {
    candidate_ = true;
    cand_onset_ = cycle;
    cand_peak_ = 0.0;
  }
}

void ContactMonitor::hrt_close_lobe(uint32_t cycle) noexcept {
  report_.in_lobe = false;
  const uint32_t width = cycle - lobe_start_;
  if (width < min_lobe_cycles_) {  // a blip: noise, not a pulse
    candidate_ = false;
    return;
  }
  if (!report_.active) return;
  last_lobe_end_ = cycle;
  // A lobe well below the episode's peak is the loop's answer to the
  // contact (the observer's after-swing), not another touch.
  if (lobe_peak_ < kSignificant * std::fabs(report_.peak_nm)) return;
  ++closed_pulses_;
  if (last_lobe_sign_ != 0 && lobe_sign_ != last_lobe_sign_) ++alternations_;
  last_lobe_sign_ = lobe_sign_;
}

// HARD-REAL-TIME.
const ContactReport& ContactMonitor::hrt_step(const ContactInput& in, uint32_t cycle) noexcept {
  if (!in.fresh) return report_;  // held data: nothing was measured
  const double c = -(in.tau_sensor_nm + motor_to_link_ * in.x3);
  if (!std::isfinite(c)) return report_;
  if (!primed_) {
    lp_ = base_ = c;
    primed_ = true;
  }
  ++steps_;
  lp_ += lp_a_ * (c - lp_);
  if (steps_ == start_cycles_) {  // the law's start is over: the baseline starts here
    base_ = lp_;
    base_v_ = 0.0;
  }
  const double r = lp_ - base_;
  // The baseline follows the motion. Over a pulse (a lobe's first tap_max_s
  // in an episode that is no handshake) it only goes on at its slope, so the
  // pulse does not leak into it (and no undershoot follows); a sustained or
  // oscillating contact it follows, as it must not drift on unequal lobes.
  const bool frozen =
      report_.in_lobe && !long_lobe_ && alternations_ < 2 && cycle - lobe_start_ < tap_max_cycles_;
  if (frozen) {
    base_ += base_v_;
  } else {
    base_ += base_v_ + base_k1_ * r;
    base_v_ += base_k2_ * r;
  }
  // The noise: the mean absolute residual of the quiet cycles after the
  // start, a sample counting at most twice the estimate (a contact's slow
  // start cannot ratchet it up). Gaussian noise: RMS = 1.2533 MAD.
  double threshold = sigma_ * 1.2533 * noise_mad_;
  if (threshold < floor_nm_) threshold = floor_nm_;
  report_.torque_nm = r;
  report_.threshold_nm = threshold;
  if (!report_.active && !report_.in_lobe && steps_ > start_cycles_) {
    double dev = std::fabs(r);
    if (dev > 2.0 * noise_mad_) dev = 2.0 * noise_mad_;
    noise_mad_ += noise_a_ * (dev - noise_mad_);
  }
  if (steps_ <= settle_cycles_) return report_;

  const double a = std::fabs(r);
  if (!report_.in_lobe) {
    if (a >= threshold) hrt_open_lobe(r, cycle);
  } else if (r * lobe_sign_ < release_ * threshold) {
    hrt_close_lobe(cycle);
    if (a >= threshold) hrt_open_lobe(r, cycle);  // straight into the other sign
  }
  if (report_.in_lobe) {
    const uint32_t width = cycle - lobe_start_ + 1;
    if (candidate_) {
      if (a > std::fabs(cand_peak_)) cand_peak_ = r;
      if (width >= min_lobe_cycles_) {  // a contact: the episode opens at the crossing
        candidate_ = false;
        report_.active = true;
        ++report_.episodes;
        report_.onset_cycle = cand_onset_;
        report_.peak_nm = cand_peak_;
        closed_pulses_ = 0;
        long_lobe_ = false;
        alternations_ = 0;
        last_lobe_sign_ = 0;
      }
    }
    if (a > lobe_peak_) lobe_peak_ = a;
    if (report_.active) {
      if (a > std::fabs(report_.peak_nm)) report_.peak_nm = r;
      if (width > tap_max_cycles_ && lobe_peak_ >= kSignificant * std::fabs(report_.peak_nm))
        long_lobe_ = true;
      last_lobe_end_ = cycle;
    }
  }
  if (report_.active) {
    const bool counted = report_.in_lobe && cycle - lobe_start_ + 1 >= min_lobe_cycles_;
    report_.pulses = static_cast<uint16_t>(closed_pulses_ + (counted ? 1u : 0u));
    report_.duration_cycles = last_lobe_end_ - report_.onset_cycle + 1;
    report_.quiet_cycles = report_.in_lobe ? 0 : cycle - last_lobe_end_;
    hrt_classify();
    if (!report_.in_lobe && report_.quiet_cycles >= gap_cycles_) report_.active = false;
  } else {
    report_.quiet_cycles = report_.in_lobe ? 0 : report_.quiet_cycles + 1;
  }
  return report_;
}

}  // namespace mrm::interaction
