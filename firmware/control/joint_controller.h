// SPDX-License-Identifier: Apache-2.0
// What one joint's controller sees and produces. Decentralized: only its own
// joint's measurement and desired trajectory, never another joint's state.
#pragma once

#include "firmware/control/param_table.h"

#include <cmath>
#include <cstdint>

namespace mrm::control {

struct JointMeasurement {
  double q_rad = 0.0;          // encoder, link angle
  double tau_sensor_nm = 0.0;  // joint torque sensor, link side
  // clang-format off
  double theta_rad = 0.0;  // motor encoder / gear ratio (link-equivalent rotor angle), when the module has one
  bool has_theta = false;
  // clang-format on
};

struct JointReference {
  double q = 0.0;    // desired angle          [rad]
  double qd = 0.0;   // desired velocity       [rad/s]
  double qdd = 0.0;  // desired acceleration   [rad/s^2]
};

// Everything a step computed, for telemetry and tests.
struct ControlOutput {
  double tau_command_nm = 0.0;          // before the torque limit (motor side)
  double tau_applied_nm = 0.0;          // after it: what goes to the amplifier
  int saturation_dir = 0;               // +1 / -1 clipped at +/- tau_max, 0 inside
  double e = 0.0, edot = 0.0;           // position and velocity errors
  double s = 0.0;                       // sliding variable (baseline: r = edot + lambda e)
  double velocity = 0.0;                // the velocity estimate the law used
  double x1 = 0.0, x2 = 0.0, x3 = 0.0;  // ESO states (0 for the baseline)
  double f_hat = 0.0;                   // friction feed-forward
  bool finite = true;                   // false: a NaN/inf appeared; the output is 0
};

// A step that commands nothing: a NaN/inf input or result, reported (finite
// false) with every output 0.
inline ControlOutput non_finite_output() noexcept {
  ControlOutput out;
  out.finite = false;
  return out;
}

// What every law reports of a step that produced a command, the same way.
inline ControlOutput command_output(double tau_command_nm, double tau_applied_nm,
                                    int saturation_dir, double e, double edot, double s,
                                    double velocity, double f_hat) noexcept {
  ControlOutput out;
  out.tau_command_nm = tau_command_nm;
  out.tau_applied_nm = tau_applied_nm;
  out.saturation_dir = saturation_dir;
  out.e = e;
  out.edot = edot;
  out.s = s;
  out.velocity = velocity;
  out.f_hat = f_hat;
  return out;
}

// A NaN/inf input must not reach any controller state (one bad sample would
// poison the filters for good): every law checks this first.
inline bool inputs_finite(const JointMeasurement& m, const JointReference& r) noexcept {
  const double in[6] = {m.q_rad, m.tau_sensor_nm, m.theta_rad, r.q, r.qd, r.qdd};
  for (double x : in) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// The common face of the ADRC law and the baselines, so the runner, the joint
// module firmware and the tests treat them alike.
class JointController {
 public:
  virtual ~JointController() = default;
  // Start at the measured angle with the desired velocity (no step at t = 0).
  virtual void reset(const JointMeasurement& m, const JointReference& r) noexcept = 0;
  // HARD-REAL-TIME: one control period. Never allocates, locks or throws.
  virtual ControlOutput hrt_step(const JointMeasurement& m, const JointReference& r) noexcept = 0;
  // HARD-REAL-TIME. `periods` periods passed without a sample since the last
  // step (lost or refused SENSOR frames, lost SYNCs; the amplifier held the
  // last command). The law's time-integrating states move on over the gap, so
  // the next sample is not read as one period after the last (that doubles a
  // velocity difference). Not called on a run without gaps; docs/frame-loss.md.
  virtual void hrt_coast(uint32_t periods) noexcept = 0;
  // HARD-REAL-TIME. The last step's applied torque was replaced by tau_nm
  // (within the limit; the yielding policy, firmware/interaction): a law with
  // an observer corrects the input it assumed. Never called when yielding is off.
  virtual void hrt_applied_instead(double tau_nm) noexcept { (void)tau_nm; }
};

// clang-format off
#define MRM_CONTROLLER_KINDS(C)   \
  C(kAdrc, "adrc")                \
  C(kBaselineSgn, "baseline-sgn") \
  C(kBaselineSat, "baseline-sat")
// clang-format on
MRM_PARAM_ENUM(ControllerKind, MRM_CONTROLLER_KINDS)
// Parses "adrc", "baseline-sgn", "baseline-sat"; false when unknown.
inline bool parse_controller_kind(const char* text, ControllerKind* out) noexcept {
  return parse_enum(text, out);
}

}  // namespace mrm::control
