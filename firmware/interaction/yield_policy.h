// SPDX-License-Identifier: Apache-2.0
// Yielding (docs/interaction.md): off by default. On a contact above a torque
// bound or on a beating the joint lowers its stiffness: the torque it applied
// before the onset (what the posture needs: gravity, friction) and a soft
// spring and damper on the tracking error, instead of the law. The applied torque moves from the
// law's to the compliant one over yield_enter_s and back over
// yield_release_s once the contact has been quiet yield_hold_s: a ramp of the
// blend weight, so the torque never steps.
//
// HARD-REAL-TIME: hrt_step() allocates nothing, locks nothing, throws nothing.
#pragma once

#include "firmware/control/joint_params.h"
#include "firmware/interaction/contact_monitor.h"
#include "firmware/interaction/interaction_params.h"
#include "firmware/util/named_enum.h"

namespace mrm::interaction {

// clang-format off
#define MRM_YIELD_STATES(C)   \
  C(kFollowing, "following")  \
  C(kEntering,  "entering")   \
  C(kHolding,   "holding")    \
  C(kReleasing, "releasing")
// clang-format on
MRM_NAMED_ENUM(YieldState, MRM_YIELD_STATES)

class YieldPolicy {
 public:
  void configure(const InteractionParams& ip, const control::JointControlParams& cp) noexcept;
  void reset() noexcept;
  bool enabled() const noexcept { return enabled_; }
  // HARD-REAL-TIME. tau_law: the law's applied torque (motor side); e, edot:
  // the tracking errors [rad, rad/s]. Returns the torque to apply (tau_law
  // when following).
  double hrt_step(const ContactReport& c, double tau_law, double e, double edot) noexcept;
  YieldState state() const noexcept { return state_; }
  double weight() const noexcept { return w_; }  // 0: the law, 1: compliant

 private:
  bool triggers(const ContactReport& c) const noexcept;

  bool enabled_ = false;
  double trigger_nm_ = 0.0, stiffness_ = 0.0, damping_ = 0.0, tau_max_ = 0.0;
  double enter_step_ = 1.0, release_step_ = 1.0;  // weight change per cycle
  double hold_lp_a_ = 0.0;                        // the law's torque before the onset
  uint32_t hold_cycles_ = 0, max_cycles_ = 0;
  uint32_t yielded_cycles_ = 0;  // since entering
  bool blocked_ = false;         // the bound ended this episode's yield
  YieldState state_ = YieldState::kFollowing;
  double w_ = 0.0, tau_hold_ = 0.0, tau_lp_ = 0.0;
  bool have_lp_ = false;
};

}  // namespace mrm::interaction
