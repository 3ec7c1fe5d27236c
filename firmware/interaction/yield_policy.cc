// SPDX-License-Identifier: Apache-2.0
#include "firmware/interaction/yield_policy.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::interaction {

namespace {
constexpr double kHoldLowpassS = 0.5;  // the law's torque before the onset: slow against a touch
}

void YieldPolicy::configure(const InteractionParams& ip,
                            const control::JointControlParams& cp) noexcept {
  const double h = cp.period_s;
  enabled_ = ip.yield_enable >= 0.5;
  trigger_nm_ = ip.yield_torque_frac * cp.gear_ratio * cp.tau_max_nm;
  stiffness_ = ip.yield_stiffness_frac * cp.tau_max_nm;
  damping_ = ip.yield_damping_frac * cp.tau_max_nm;
  tau_max_ = cp.tau_max_nm;
  enter_step_ = h / ip.yield_enter_s;
  release_step_ = h / ip.yield_release_s;
  hold_lp_a_ = h / kHoldLowpassS;
  const double hold = ip.yield_hold_s / h;
  hold_cycles_ = hold < 1.0 ? 1u : static_cast<uint32_t>(hold + 0.5);
  max_cycles_ = static_cast<uint32_t>(ip.yield_max_s / h + 0.5);
  reset();
}

void YieldPolicy::reset() noexcept {
  state_ = YieldState::kFollowing;
  w_ = tau_hold_ = tau_lp_ = 0.0;
  have_lp_ = false;
  yielded_cycles_ = 0;
  blocked_ = false;
}

bool YieldPolicy::triggers(const ContactReport& c) const noexcept {
  if (!c.active || blocked_) return false;
  return (c.in_lobe && std::fabs(c.torque_nm) >= trigger_nm_) || c.klass == ContactClass::kBeating;
}

// HARD-REAL-TIME.
double YieldPolicy::hrt_step(const ContactReport& c, double tau_law, double e,
                             double edot) noexcept {
  if (!enabled_) return tau_law;
  if (!c.active) blocked_ = false;
  switch (state_) {
    case YieldState::kFollowing:
      if (!triggers(c)) {
        tau_lp_ = have_lp_ ? tau_lp_ + hold_lp_a_ * (tau_law - tau_lp_) : tau_law;
        have_lp_ = true;
        return tau_law;
      }
      tau_hold_ = have_lp_ ? tau_lp_ : tau_law;
      yielded_cycles_ = 0;
      state_ = YieldState::kEntering;
      break;
    case YieldState::kEntering:
    case YieldState::kHolding:
      // A contact that never seems to end (the compliant joint's own motion
      // reads as one) is bounded: back to the law, no new yield this episode.
      if (++yielded_cycles_ >= max_cycles_) {
        blocked_ = true;
        state_ = YieldState::kReleasing;
      } else if (!c.in_lobe && c.quiet_cycles >= hold_cycles_) {
        state_ = YieldState::kReleasing;
      }
      break;
    case YieldState::kReleasing:
      if (triggers(c)) state_ = YieldState::kEntering;
      break;
  }
  if (state_ == YieldState::kEntering) {
    w_ += enter_step_;
    if (w_ >= 1.0) {
      w_ = 1.0;
      state_ = YieldState::kHolding;
    }
  } else if (state_ == YieldState::kReleasing) {
    w_ -= release_step_;
    if (w_ <= 0.0) {
      w_ = 0.0;
      state_ = YieldState::kFollowing;
    }
  }
  // A smoothstep of the weight: the torque's slope is continuous at both ends.
  const double s = w_ * w_ * (3.0 - 2.0 * w_);
  const double compliant = control::clip(tau_hold_ - stiffness_ * e - damping_ * edot, tau_max_);
  return (1.0 - s) * tau_law + s * compliant;
}

}  // namespace mrm::interaction
