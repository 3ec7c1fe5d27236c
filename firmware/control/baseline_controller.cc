#include "firmware/control/baseline_controller.h"

#include "firmware/control/math.h"
#include "firmware/control/torque_limit.h"

namespace mrm::control {

BaselineController::BaselineController(const JointControlParams& p,
                                       bool saturated_switching) noexcept
    : p_(p),
      use_sat_(saturated_switching),
      inertia_(p.rotor_inertia_kgm2 * p.gear_ratio),
      est_{p.bf_hat_nms_per_rad, p.fc_hat_nm, p.fs_hat_nm, p.ftau_hat_s2_per_rad2} {
  vel_.configure(p.velocity_filter_hz, p.period_s);
  adapt_.configure(est_.as_vector(), p.adapt_bound_frac, p.adapt_gain, p.adapt_deadzone_rad_s);
}

void BaselineController::reset(const JointMeasurement& m, const JointReference& r) noexcept {
  vel_.reset(m.q_rad, r.qd);
  adapt_.reset();
}

// HARD-REAL-TIME.
ControlOutput BaselineController::step(const JointMeasurement& m,
                                       const JointReference& r) noexcept {
  ControlOutput out;
  // A NaN/inf input must not reach any state (one bad sample would poison
  // the filters for good): report it and command nothing.
  const double in[5] = {m.q_rad, m.tau_sensor_nm, r.q, r.qd, r.qdd};
  if (!all_finite(in, 5)) {
    out.finite = false;
    return out;
  }
  const double lambda = p_.eta_per_s;
  const double v = vel_.update(m.q_rad);
  const double e = m.q_rad - r.q;
  const double edot = v - r.qd;
  const double rr = edot + lambda * e;
  const FrictionFeedforward ff = friction_feedforward(est_, v, r.qd, p_.friction_v_eps_rad_s);
  const double u_u = saturated_robust_term(rr, p_.rho_f_nm, p_.eps_f_rad_s);
  const Vec4 u_pv = per_parameter_robust_term(ff.Y, rr, p_.rho_n_nm, p_.eps_n);
  const double switching = use_sat_ ? sat(rr / p_.baseline_eps_h_rad_s) : sgn(rr);
  const double tau_fb = m.tau_sensor_nm / p_.gear_ratio;
  const double tau_c = tau_fb + ff.f_hat +
                       inertia_ * (r.qdd - 2.0 * lambda * edot - lambda * lambda * e) + u_u +
                       ff.Y.dot(adapt_.theta() + u_pv) - p_.baseline_rho_h_nm * switching;
  if (!std::isfinite(tau_c)) {
    out.finite = false;
    return out;
  }
  const TorqueLimitResult limited = apply_torque_limit(tau_c, p_.tau_max_nm);
  const double tau_a = limited.tau_nm;
  const int sat_dir = limited.active_dir;
  adapt_.update(ff.Y, rr, p_.period_s, sat_dir);
  out.tau_command_nm = tau_c;
  out.tau_applied_nm = tau_a;
  out.saturation_dir = sat_dir;
  out.e = e;
  out.edot = edot;
  out.s = rr;
  out.velocity = v;
  out.f_hat = ff.f_hat;
  return out;
}

}  // namespace mrm::control
