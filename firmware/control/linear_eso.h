// SPDX-License-Identifier: Apache-2.0
// Third-order linear extended state observer (the paper's (30)-(33), Gao's
// bandwidth parametrisation L = [3 w0, 3 w0^2, w0^3]), forward-Euler in time.
// Deviations (docs/control-law.md): all three corrections are +L_j (x1 - x1_hat)
// (the paper's (31) flips the second); x2's derivative includes x3; the
// observer is driven by the whole APPLIED torque after saturation (u_e), not by
// u_in3 alone, so x3 estimates only what the model does not explain.
// Stability: keep w0 h <= 0.3 (the loop goes unstable near w0 h = 1.05).
// HARD-REAL-TIME.
#pragma once

namespace mrm::control {

class LinearEso {
 public:
  void reset(double x1, double x2, double x3) noexcept {
    x1_ = x1;
    x2_ = x2;
    x3_ = x3;
  }
  // One step of length h with bandwidth w0: innovation q - x1, known input
  // u_e = b0 (tau_applied - tau_sensor/gamma - f_hat) [rad/s^2].
  void update(double q, double u_e, double w0, double h) noexcept {
    const double innovation = q - x1_;
    const double x1 = x1_ + h * (x2_ + 3.0 * w0 * innovation);
    const double x2 = x2_ + h * (x3_ + u_e + 3.0 * w0 * w0 * innovation);
    const double x3 = x3_ + h * (w0 * w0 * w0 * innovation);
    x1_ = x1;
    x2_ = x2;
    x3_ = x3;
  }
  // The known input of the last step was u_e_assumed; it is now known to have
  // been u_e_assumed + du (the sensor torque that acted over that interval
  // arrives one sample later). Forward Euler: only x2 saw the input.
  void correct_last_input(double du, double h) noexcept { x2_ += h * du; }
  // One step of length h with no measurement (a lost sample): the model
  // alone, under the known input u_e the last step assumed (the amplifier
  // held the command). No innovation: x3 stays, x1 and x2 move on.
  void predict(double u_e, double h) noexcept {
    const double x1 = x1_ + h * x2_;
    const double x2 = x2_ + h * (x3_ + u_e);
    x1_ = x1;
    x2_ = x2;
  }
  double x1() const noexcept { return x1_; }  // position estimate [rad]
  double x2() const noexcept { return x2_; }  // velocity estimate [rad/s]
  double x3() const noexcept { return x3_; }  // lumped disturbance h [rad/s^2]

 private:
  double x1_ = 0.0, x2_ = 0.0, x3_ = 0.0;
};

}  // namespace mrm::control
