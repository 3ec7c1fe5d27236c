// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/adrc_controller.h"

#include "firmware/control/math.h"

namespace mrm::control {

AdrcController::AdrcController(const JointControlParams& p) noexcept
    : p_(p),
      inertia_(p.rotor_inertia_kgm2 * p.gear_ratio),
      b0_(1.0 / (p.rotor_inertia_kgm2 * p.gear_ratio)),
      tsm_(p.tsm_q / p.tsm_p, p.tsm_delta_rad),
      friction_(p) {
  vel_.configure(p.velocity_filter_hz, p.period_s);
  fscale_.configure(p.friction_scale_gain_per_s, p.friction_scale_min, p.friction_scale_max,
                    p.friction_scale_floor_nm, p.friction_scale_band);
  torque_fb_.configure(p.torque_fb_direct_share, p.torque_fb_lowpass_hz, p.period_s);
  elastic_.configure(p);
}

void AdrcController::reset(const JointMeasurement& m, const JointReference& r) noexcept {
  elastic_.reset(m);
  const JointPositions at = elastic_.hrt_update(m, true);
  eso_.reset(at.rotor, r.qd, 0.0);
  vel_.reset(at.position, r.qd);
  friction_.reset();
  fscale_.reset();
  elapsed_s_ = 0.0;
  tau_sensed_prev_ = m.tau_sensor_nm / p_.gear_ratio;
  torque_fb_.reset(tau_sensed_prev_);
  u_e_prev_ = 0.0;
  tau_a_prev_ = 0.0;
}

// HARD-REAL-TIME. Over a gap the amplifier held the last command: the ESO
// predicts under the last step's input, the velocity filter's next
// difference spans the gap, and the law's clock (the ESO ramp, the torque
// feedback's start) moves on.
void AdrcController::hrt_coast(uint32_t periods) noexcept {
  const double h = p_.period_s;
  for (uint32_t i = 0; i < periods; ++i) {
    eso_.predict(u_e_prev_, h);
    elapsed_s_ += h;
  }
  vel_.skip(periods);
}

// HARD-REAL-TIME. Forward Euler: only x2 saw the last input (linear_eso.h),
// and a coast goes on under the torque that really acts.
void AdrcController::hrt_applied_instead(double tau_nm) noexcept {
  const double du = b0_ * (tau_nm - tau_a_prev_);
  eso_.correct_last_input(du, p_.period_s);
  u_e_prev_ += du;
  tau_a_prev_ = tau_nm;
}

// HARD-REAL-TIME.
ControlOutput AdrcController::hrt_step(const JointMeasurement& m,
                                       const JointReference& r) noexcept {
  if (!inputs_finite(m, r)) return non_finite_output();  // report it, command nothing
  const double h = p_.period_s;
  // 0. The sensed link torque, motor side. Sensor-synchronous ESO: the last
  // step assumed the interval's link torque was tau_sensed_prev_; this sample
  // is the torque that really acted at its end, under the command held over
  // it. Correct that step's input, so that x3 carries the disturbance and not
  // the one-sample lag of the sensor (docs/loop-analysis.md).
  const double tau_sensed = m.tau_sensor_nm / p_.gear_ratio;
  eso_.correct_last_input(-b0_ * (tau_sensed - tau_sensed_prev_), h);
  tau_sensed_prev_ = tau_sensed;
  // 1. Errors. The velocity comes from the filtered difference or the ESO.
  // An elastic module (elastic_sensing.h): the ESO observes the rotor, the
  // errors are taken on the rotor less its low-passed deflection; rigid: q.
  const bool starting = elapsed_s_ < p_.torque_fb_start_s;
  const JointPositions at = elastic_.hrt_update(m, starting);
  const double v_filtered = vel_.update(at.position);
  const double v = (p_.velocity_source == VelocitySource::kEsoX2) ? eso_.x2() : v_filtered;
  const double e = at.position - r.q;
  const double edot = v - r.qd;
  // 2. Nonsingular TSM: s = e2 + beta g.
  const TsmTerm tsm = tsm_.hrt_term(e);
  const double s = sliding_surface(e, edot, p_.eta_per_s, p_.beta, tsm.g);
  // 3. Desired acceleration: s' = -k s - e.
  const double a_d =
      r.qdd - p_.eta_per_s * edot - p_.beta * tsm.g_prime * edot - p_.k_per_s * s - e;
  // 4-5. Friction feed-forward on the desired velocity, robust terms on s.
  const RobustFrictionLaw::Terms f = friction_.hrt_terms(v, r.qd, s);
  // 4'. The feed-forward times the friction-scale observer's factor lambda
  // (step 9). With the Stribeck term at v, its slope is compensated for the
  // part lambda - 1 the estimates lack, so the loop sees the estimates' own
  // Stribeck dip whatever the scale (docs/loop-analysis.md); at lambda = 1
  // the feed-forward is f_hat exactly.
  const double f_model = (p_.stribeck_velocity == StribeckVelocity::kMeasured)
                             ? friction_.hrt_model_measured(v, r.qd)
                             : f.ff.f_hat;
  const double lambda = fscale_.applied();
  const double dip = elementary::pow(lambda, p_.friction_scale_dip_exponent) - 1.0;
  const double f_ff = lambda * f.ff.f_hat + dip * (f_model - f.ff.f_hat);
  // 6. Command: torque feedback (split, torque_feedback.h) + friction +
  // inertia (a_d - x3) + robust + adaptive.
  const double tau_fb = torque_fb_.update(tau_sensed, starting);
  const double tau_c = tau_fb + f_ff + inertia_ * (a_d - eso_.x3()) + f.u_u + f.adaptive;
  // Never put a NaN on the wire: report it, command nothing, keep states.
  if (!std::isfinite(tau_c)) return non_finite_output();
  // 7. The torque limit, the adaptation with projection and anti-windup.
  const TorqueLimitResult limited = friction_.hrt_limit_and_adapt(tau_c, f, s);
  const double tau_a = limited.tau_nm;
  // 8. ESO, driven by the applied torque. Bandwidth ramps up after start so the
  // initial innovation does not kick x3.
  const double ramp = (p_.eso_ramp_s > 0.0 && elapsed_s_ < p_.eso_ramp_s)
                          ? (0.2 + 0.8 * elapsed_s_ / p_.eso_ramp_s)
                          : 1.0;
  u_e_prev_ = b0_ * (tau_a - tau_sensed - f_ff);
  tau_a_prev_ = tau_a;
  eso_.update(at.rotor, u_e_prev_, p_.eso_omega0_rad_s * ramp, h);
  // 9. The friction scale from what the ESO lumps, once its bandwidth is whole.
  if (elapsed_s_ >= p_.eso_ramp_s) fscale_.update(eso_.x3(), b0_, f_model, h);
  elapsed_s_ += h;

  ControlOutput out = command_output(tau_c, tau_a, limited.active_dir, e, edot, s, v, f_ff);
  out.x1 = eso_.x1();
  out.x2 = eso_.x2();
  out.x3 = eso_.x3();
  const double state[3] = {eso_.x1(), eso_.x2(), eso_.x3()};
  out.finite = all_finite(state, 3);
  if (!out.finite) {  // the observer diverged: the output is 0, as documented
    out.tau_command_nm = 0.0;
    out.tau_applied_nm = 0.0;
    out.saturation_dir = 0;
  }
  return out;
}

}  // namespace mrm::control
