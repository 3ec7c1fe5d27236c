#include "firmware/control/baseline_controller.h"

#include "firmware/control/math.h"
#include "firmware/control/torque_limit.h"

namespace mrm::control {

BaselineController::BaselineController(const JointControlParams& p,
                                       bool saturated_switching) noexcept
    : p_(p),
      use_sat_(saturated_switching),
      inertia_(p.rotor_inertia_kgm2 * p.gear_ratio),
      est_{p.bf_hat_nms_per_rad, p.fc_hat_nm, p.fs_hat_nm, p.ftau_hat_s2_per_rad2},
      gains_{p.friction_v_eps_rad_s, p.rho_f_nm, p.eps_f_rad_s, p.rho_n_nm, p.eps_n} {
  vel_.configure(p.velocity_filter_hz, p.period_s);
  adapt_.configure(est_.as_vector(), p.adapt_bound_frac, p.adapt_gain, p.adapt_deadzone_rad_s);
}

void BaselineController::reset(const JointMeasurement& m, const JointReference& r) noexcept {
  vel_.reset(m.q_rad, r.qd);
  adapt_.reset();
}

// HARD-REAL-TIME.
ControlOutput BaselineController::hrt_step(const JointMeasurement& m,
                                           const JointReference& r) noexcept {
  ControlOutput out;
  if (!inputs_finite(m, r)) {  // report it and command nothing
    out.finite = false;
    return out;
  }
  const double lambda = p_.eta_per_s;
  const double v = vel_.update(m.q_rad);
  const double e = m.q_rad - r.q;
  const double edot = v - r.qd;
  const double rr = edot + lambda * e;
  // 4-5. Friction feed-forward on the desired velocity, robust terms on rr.
  const RobustFriction rf = robust_friction(est_, gains_, v, r.qd, rr);
  const FrictionFeedforward& ff = rf.ff;
  const double u_u = rf.u_u;
  const Vec4& u_pv = rf.u_pv;
  const double switching = use_sat_ ? sat(rr / p_.baseline_eps_h_rad_s) : sgn(rr);
  const double tau_fb = m.tau_sensor_nm / p_.gear_ratio;
  const double tau_c = tau_fb + ff.f_hat +
                       inertia_ * (r.qdd - 2.0 * lambda * edot - lambda * lambda * e) + u_u +
                       dot4(ff.Y, adapt_.theta() + u_pv) - p_.baseline_rho_h_nm * switching;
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
