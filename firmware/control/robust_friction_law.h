// SPDX-License-Identifier: Apache-2.0
// Steps 4, 5 and 7 of docs/control-law.md as one object, because the ADRC law
// (on s) and the baseline (on r) share them term for term: the friction
// feed-forward on the desired velocity, the robust terms on the sliding
// variable, then, once the command is limited, the adaptive integral's step
// with its anti-windup. Each law adds the terms into its own command in its
// own order (the sum's order is part of the bit-exact golden traces).
// HARD-REAL-TIME: nothing here allocates or throws.
#pragma once

#include "firmware/control/friction_compensation.h"
#include "firmware/control/joint_params.h"
#include "firmware/control/torque_limit.h"

namespace mrm::control {

class RobustFrictionLaw {
 public:
  explicit RobustFrictionLaw(const JointControlParams& p) noexcept;
  void reset() noexcept { adapt_.reset(); }

  struct Terms {
    FrictionFeedforward ff;  // f_hat and the regressor Y
    double u_u;              // -rho_f sat(s / eps_f)
    double adaptive;         // Y (theta + u_pv): the adaptive integral and the per-parameter terms
  };
  // HARD-REAL-TIME. Steps 4-5 at measured velocity v, desired velocity w, on
  // the sliding variable s.
  Terms hrt_terms(double v, double w, double s) const noexcept;
  // HARD-REAL-TIME. The model friction with its Stribeck term at v
  // (friction_model_measured).
  double hrt_model_measured(double v, double w) const noexcept {
    return friction_model_measured(est_, v, w, gains_.v_eps);
  }
  // HARD-REAL-TIME. The torque limit on the command tau_c, then step 7 on the
  // terms of this period (an update that would push further into the limit
  // is skipped).
  TorqueLimitResult hrt_limit_and_adapt(double tau_c, const Terms& t, double s) noexcept;

  const AdaptiveFrictionIntegral& adaptation() const noexcept { return adapt_; }

 private:
  FrictionEstimate est_;
  RobustFrictionGains gains_;
  double tau_max_nm_;
  double period_s_;
  AdaptiveFrictionIntegral adapt_;
};

}  // namespace mrm::control
