// SPDX-License-Identifier: Apache-2.0
#include "firmware/interaction/contact_monitor.h"

#include <cmath>

#include "firmware/control/elementary.h"

namespace mrm::interaction {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kSignificant = 0.35;  // share of the episode's peak a lobe must reach
constexpr double kStartMarginS = 0.3;  // the torque feedback's hand-over settles

uint32_t cycles_of(double seconds, double h) noexcept {
  const double c = seconds / h;
  return c < 1.0 ? 1u : static_cast<uint32_t>(c + 0.5);
}
}  // namespace

void ContactMonitor::configure(const InteractionParams& ip,
                               const control::JointControlParams& cp) noexcept {
  const double h = cp.period_s;
  motor_to_link_ = cp.rotor_inertia_kgm2 * cp.gear_ratio * cp.gear_ratio;
  const double lp_a = -control::elementary::expm1(-kTwoPi * ip.residual_lowpass_hz * h);
  const double w = kTwoPi * ip.baseline_hz * h;  // per cycle
  const double noise_a = h / ip.noise_window_s < 1.0 ? h / ip.noise_window_s : 1.0;
  const double friction = cp.fs_hat_nm > cp.fc_hat_nm ? cp.fs_hat_nm : cp.fc_hat_nm;
  peak_gain_ = ip.peak_gain;
  peak_decay_ = std::exp(-h / ip.peak_window_s);
  // The threshold the envelope sets rises by at most the floor in peak_rise_s.
  peak_rise_ = h / ip.peak_rise_s;
  sensed_.configure(lp_a, w, noise_a, ip.onset_floor_frac * cp.gear_ratio * cp.tau_max_nm,
                    ip.onset_sigma);
  observed_.configure(lp_a, w, noise_a, ip.x3_floor_friction * cp.gear_ratio * friction,
                      ip.onset_sigma);
  release_ = ip.release_frac;
  // The law's own start (ESO ramp, the torque feedback taking up gravity)
  // passes, then two time constants of the baseline, before anything is a contact.
  start_cycles_ = cycles_of(cp.eso_ramp_s + cp.torque_fb_start_s + kStartMarginS, h);
  settle_cycles_ = start_cycles_ + cycles_of(2.0 / (kTwoPi * ip.baseline_hz), h);
  gap_cycles_ = cycles_of(ip.gap_s, h);
  min_lobe_cycles_ = cycles_of(ip.min_lobe_s, h);
  tap_max_cycles_ = cycles_of(ip.tap_max_s, h);
  beat_pulses_ = static_cast<uint32_t>(ip.beat_min_pulses);
  reset();
}

void ContactMonitor::reset() noexcept {
  steps_ = 0;
  sensed_.reset();
  observed_.reset();
  lobe_sign_ = last_lobe_sign_ = 0;
  lobe_start_ = last_lobe_end_ = 0;
  candidate_ = long_lobe_ = false;
  alternations_ = 0;
  closed_pulses_ = 0;
  cand_onset_ = 0;
  cand_peak_ = lobe_peak_ = 0.0;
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
  // The two channels, link side: the sensed torque (a contact on the link)
  // and the observer's lumped disturbance (one in the motor equation).
  const double cs = -in.tau_sensor_nm, cx = -motor_to_link_ * in.x3;
  if (!std::isfinite(cs) || !std::isfinite(cx)) return report_;
  ++steps_;
  // Over a pulse (a lobe's first tap_max_s in an episode that is no
  // handshake) the baselines only go on at their slope, so the pulse does
  // not leak into them (no undershoot follows); a sustained or oscillating
  // contact they follow, as they must not drift on unequal lobes.
  const bool frozen =
      report_.in_lobe && !long_lobe_ && alternations_ < 2 && cycle - lobe_start_ < tap_max_cycles_;
  const double rs = sensed_.hrt_update(cs, frozen), rx = observed_.hrt_update(cx, frozen);
  if (steps_ == start_cycles_) {  // the law's start is over: the baselines start here
    sensed_.restart();
    observed_.restart();
  }
  if (!report_.active && !report_.in_lobe && steps_ > start_cycles_) {
    sensed_.hrt_learn(rs);
    observed_.hrt_learn(rx);
    const bool settled = steps_ > settle_cycles_;
    sensed_.hrt_learn_peak(rs, peak_gain_, peak_decay_, peak_rise_, settled);
    observed_.hrt_learn_peak(rx, peak_gain_, peak_decay_, peak_rise_, settled);
  }
  // The channel further above its threshold speaks: its residual is the
  // estimate, |r| / threshold the score the lobes are cut on.
  const double ts = sensed_.threshold(), tx = observed_.threshold();
  const double zs = std::fabs(rs) / ts, zx = std::fabs(rx) / tx;
  const double r = zs >= zx ? rs : rx;
  const double threshold = zs >= zx ? ts : tx;
  report_.torque_nm = r;
  report_.threshold_nm = threshold;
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
