// SPDX-License-Identifier: Apache-2.0
// The baseline contact detector: the generalized-momentum observer residual
// (De Luca et al.; Haddadin, De Luca, Albu-Schaeffer, "Robot Collisions",
// IEEE T-RO 2017) of one joint module, with a threshold. Decentralized, it
// knows only what the module declares and measures: the rotor's inertia and
// gear (J = Im gamma, motor side), its friction estimates, the motor command
// it sent (clipped at its limit), the sensed joint torque and the encoder.
// The rotor's equation  J qdd = tau_m - f(qd) - tau_s / gamma - d  gives
//   r = K (J v - J v0 - integral(tau_m - f_hat(v) - tau_s / gamma + r) dt),
// a first-order filter of the torque the model does not explain (dr/dt =
// K (d_hat - r)): the contact when it acts in the motor equation (mode B),
// nothing of a contact the torque sensor carries (mode A: the link's inertia
// and gravity, which would separate it, are not the module's to know).
#pragma once

#include "firmware/control/friction_compensation.h"
#include "firmware/control/joint_params.h"

namespace mrm::eval {

struct MomentumObserverParams {
  double gain_per_s = 100.0;  // K: the residual's bandwidth
};

class MomentumObserver {
 public:
  MomentumObserver(const control::JointControlParams& module, const MomentumObserverParams& p);
  // One control cycle: the encoder now, the sensed torque now, the command
  // applied over the coming period. Returns the residual [Nm, motor side].
  double step(double encoder_rad, double tau_sensor_nm, double tau_command_nm) noexcept;
  double residual() const noexcept { return r_; }

 private:
  control::FrictionEstimate friction_;
  double h_, j_, gamma_, tau_max_, v_eps_, k_;
  bool started_ = false, have_v_ = false;
  double q_prev_ = 0.0, p0_ = 0.0, integral_ = 0.0, r_ = 0.0;
  double u_prev_ = 0.0;  // the known input over the last period
};

}  // namespace mrm::eval
