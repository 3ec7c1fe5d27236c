// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/robust_friction_law.h"

#include "firmware/control/math.h"

namespace mrm::control {

RobustFrictionLaw::RobustFrictionLaw(const JointControlParams& p) noexcept
    : est_{p.bf_hat_nms_per_rad, p.fc_hat_nm, p.fs_hat_nm, p.ftau_hat_s2_per_rad2},
      gains_{p.friction_v_eps_rad_s, p.rho_f_nm, p.eps_f_rad_s, p.rho_n_nm, p.eps_n},
      tau_max_nm_(p.tau_max_nm),
      period_s_(p.period_s) {
  adapt_.configure(est_.as_vector(), p.adapt_bound_frac, p.adapt_gain, p.adapt_deadzone_rad_s);
}

// HARD-REAL-TIME.
RobustFrictionLaw::Terms RobustFrictionLaw::hrt_terms(double v, double w, double s) const noexcept {
  const RobustFriction rf = robust_friction(est_, gains_, v, w, s);
  return Terms{rf.ff, rf.u_u, dot4(rf.ff.Y, adapt_.theta() + rf.u_pv)};
}

// HARD-REAL-TIME.
TorqueLimitResult RobustFrictionLaw::hrt_limit_and_adapt(double tau_c, const Terms& t,
                                                         double s) noexcept {
  const TorqueLimitResult limited = apply_torque_limit(tau_c, tau_max_nm_);
  adapt_.update(t.ff.Y, s, period_s_, limited.active_dir);
  return limited;
}

}  // namespace mrm::control
