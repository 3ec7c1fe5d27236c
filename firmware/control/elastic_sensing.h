// SPDX-License-Identifier: Apache-2.0
// The elastic joint's positions, from the module's declaration
// (joint_params.h: torque_sensor_stiffness_nm_per_rad, position_sensors).
// With a spring Ks between the gear and the link, the ESO's model
// theta'' = b0 (tau - f - tau_s/gamma) is exact for the ROTOR angle theta,
// not for the link angle q (docs/loop-analysis.md, the elastic joint):
//   rotor    theta = the motor encoder / gamma, or q + tau_s/Ks (link only);
//   position theta - LP(d): the rotor angle less the low-passed deflection
//            d (tau_s/Ks, or theta - q with both encoders), so the feedback is
//            collocated with the motor at the resonance and the static
//            deflection is no tracking error.
// Rigid (Ks = 0): both are q, untouched.
// HARD-REAL-TIME.
#pragma once

#include "firmware/control/joint_controller.h"
#include "firmware/control/joint_params.h"
#include "firmware/control/math.h"

namespace mrm::control {

struct JointPositions {
  double rotor;     // what the ESO observes [rad, link-equivalent]
  double position;  // what the errors and the velocity are taken on [rad]
};

class ElasticSensing {
 public:
  void configure(const JointControlParams& p) noexcept {
    ks_ = p.torque_sensor_stiffness_nm_per_rad;
    sensors_ = p.position_sensors;
    lp_a_ = first_order_lowpass_gain(p.torque_fb_lowpass_hz, p.period_s);
  }
  bool elastic() const noexcept { return ks_ > 0.0; }
  void reset(const JointMeasurement& m) noexcept { d_lp_ = elastic() ? deflection(m) : 0.0; }
  // One sample. While `starting` (the torque feedback's start rule) the
  // low-pass follows the sample, as the torque feedback's does.
  JointPositions hrt_update(const JointMeasurement& m, bool starting) noexcept {
    if (!elastic()) return {m.q_rad, m.q_rad};
    const double d = deflection(m);
    d_lp_ += (starting ? 1.0 : lp_a_) * (d - d_lp_);
    const double rotor = motor_angle(m) ? m.theta_rad : m.q_rad + m.tau_sensor_nm / ks_;
    return {rotor, rotor - d_lp_};
  }

 private:
  bool motor_angle(const JointMeasurement& m) const noexcept {
    return m.has_theta && sensors_ != PositionSensors::kLink;
  }
  double deflection(const JointMeasurement& m) const noexcept {
    if (m.has_theta && sensors_ == PositionSensors::kBoth) return m.theta_rad - m.q_rad;
    return m.tau_sensor_nm / ks_;
  }
  double ks_ = 0.0, lp_a_ = 1.0, d_lp_ = 0.0;
  PositionSensors sensors_ = PositionSensors::kLink;
};

}  // namespace mrm::control
