// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/baseline_controller.h"

#include "firmware/control/math.h"

namespace mrm::control {

BaselineController::BaselineController(const JointControlParams& p,
                                       bool saturated_switching) noexcept
    : p_(p),
      use_sat_(saturated_switching),
      inertia_(p.rotor_inertia_kgm2 * p.gear_ratio),
      friction_(p) {
  vel_.configure(p.velocity_filter_hz, p.period_s);
}

void BaselineController::reset(const JointMeasurement& m, const JointReference& r) noexcept {
  vel_.reset(m.q_rad, r.qd);
  friction_.reset();
}

// HARD-REAL-TIME.
ControlOutput BaselineController::hrt_step(const JointMeasurement& m,
                                           const JointReference& r) noexcept {
  if (!inputs_finite(m, r)) return non_finite_output();  // report it, command nothing
  const double lambda = p_.eta_per_s;
  const double v = vel_.update(m.q_rad);
  const double e = m.q_rad - r.q;
  const double edot = v - r.qd;
  const double rr = edot + lambda * e;
  // 4-5. Friction feed-forward on the desired velocity, robust terms on rr.
  const RobustFrictionLaw::Terms f = friction_.hrt_terms(v, r.qd, rr);
  const double switching = use_sat_ ? sat(rr / p_.baseline_eps_h_rad_s) : sgn(rr);
  const double tau_fb = m.tau_sensor_nm / p_.gear_ratio;
  const double tau_c = tau_fb + f.ff.f_hat +
                       inertia_ * (r.qdd - 2.0 * lambda * edot - lambda * lambda * e) + f.u_u +
                       f.adaptive - p_.baseline_rho_h_nm * switching;
  if (!std::isfinite(tau_c)) return non_finite_output();
  const TorqueLimitResult limited = friction_.hrt_limit_and_adapt(tau_c, f, rr);
  return command_output(tau_c, limited.tau_nm, limited.active_dir, e, edot, rr, v, f.ff.f_hat);
}

}  // namespace mrm::control
