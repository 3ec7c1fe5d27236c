// SPDX-License-Identifier: Apache-2.0
#include "firmware/module/identification_mode.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::module {

namespace {
// The identification controller's own velocity bound, as a share of the
// user's limit: above the excitation's (0.8) and below the fault.
constexpr double kVelocityShare = 0.9;
constexpr double kVelocityFilterHz = 100.0;
constexpr double kSpringShare = 0.65;  // of the sensor spring's mode (46 Hz at 1e4 Nm/rad)
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

MRM_DEFINE_PARAM_TABLE(identification_param_table, IdentificationParams, MRM_IDENTIFICATION_PARAMS)

void IdentificationMode::configure(const IdentificationParams& p,
                                   const control::JointControlParams& c, int joint,
                                   int joints) noexcept {
  p_ = p;
  h_ = c.period_s;
  excitation_.plan(p, joint, joints);
  // PID on J = 2 Im gamma (link coordinates, motor torque): poles near w,
  // overdamped there so that a module carrying much more stays damped.
  inertia_ = 2.0 * c.rotor_inertia_kgm2 * c.gear_ratio;
  const double w = p.bandwidth_rad_s;
  kp_ = inertia_ * w * w;
  kd_ = 4.0 * inertia_ * w;  // damping 2 at the guess: still 0.5 on 16 x its inertia
  ki_ = kp_ * w / 8.0;
  timeout_ = p.timeout_s > 0.0 ? p.timeout_s : excitation_.duration_s() + 5.0;
  // The velocity filter stays below a declared sensor spring's mode (the
  // rotor against a locked link, sqrt(Ks / (Im gamma^2))): at 100 Hz the D
  // term feeds it, and where the Stribeck dip takes the friction's damping
  // the spring joint breaks into a limit cycle at the torque limit.
  double filter_hz = kVelocityFilterHz;
  if (control::is_elastic(c)) {
    const double rotor = c.rotor_inertia_kgm2 * c.gear_ratio * c.gear_ratio;
    const double mode_hz = std::sqrt(c.torque_sensor_stiffness_nm_per_rad / rotor) / kTwoPi;
    filter_hz = std::fmin(filter_hz, kSpringShare * mode_hz);
  }
  vel_.configure(filter_hz, h_);
}

void IdentificationMode::start(double q0) noexcept {
  q0_ = q0;
  t_ = 0.0;
  integral_ = 0.0;
  vel_.reset(q0, 0.0);
}

// HARD-REAL-TIME.
IdentificationOutput IdentificationMode::hrt_step(double q) noexcept {
  IdentificationOutput out;
  const double v = vel_.update(q);
  if (std::fabs(q - q0_) > p_.span_rad) {
    out.fault = FaultCode::kPositionLimit;
  } else if (std::fabs(v) > p_.velocity_max_rad_s) {
    out.fault = FaultCode::kVelocityLimit;
  }
  if (t_ > timeout_) out.timed_out = true;
  if (out.fault != FaultCode::kNone || out.timed_out) return out;
  const ExcitationReference r = excitation_.reference(t_);
  const double e = q0_ + r.q - q;
  double u = inertia_ * r.qdd + kp_ * e + kd_ * (r.qd - v) + ki_ * integral_;
  // Past kVelocityShare of the velocity limit (a heavy link falling faster
  // than the gains, sized on 2 Im gamma, can hold), the whole torque brakes:
  // the user's limit binds the joint, not its gains.
  const bool braking = std::fabs(v) > kVelocityShare * p_.velocity_max_rad_s;
  if (braking) u = v > 0.0 ? -p_.torque_max_nm : p_.torque_max_nm;
  out.tau_nm = control::clip(u, p_.torque_max_nm);
  out.saturated = out.tau_nm != u || braking;
  // Anti-windup: the integral stops while the output is clipped its way.
  if (!out.saturated || (u > 0.0) != (e > 0.0)) integral_ += e * h_;
  t_ += h_;
  return out;
}

}  // namespace mrm::module
