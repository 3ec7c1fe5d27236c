// SPDX-License-Identifier: Apache-2.0
// The "existing method" to compare against (docs/control-law.md, Baseline): the
// same torque-feedback robust friction controller without ESO and without TSM,
//   tau = tau_f/gamma + f_hat + J (qdd_d - 2 lambda edot - lambda^2 e)
//         + u_u + Y (theta + u_pv) - rho_h sgn(r),  r = edot + lambda e,
// lambda = eta. The sgn variant shows the chattering of the paper's Fig. 16;
// the sat(r / eps_h) variant is the fairer comparison. Same sensors, same
// robust parameters, same velocity estimate as the ADRC law.
#pragma once

#include "firmware/control/joint_controller.h"
#include "firmware/control/joint_params.h"
#include "firmware/control/robust_friction_law.h"
#include "firmware/control/velocity_filter.h"

namespace mrm::control {

class BaselineController final : public JointController {
 public:
  BaselineController(const JointControlParams& p, bool saturated_switching) noexcept;
  void reset(const JointMeasurement& m, const JointReference& r) noexcept override;
  ControlOutput hrt_step(const JointMeasurement& m, const JointReference& r) noexcept override;
  // A gap: the next velocity difference spans it (the law has no other clock).
  void hrt_coast(uint32_t periods) noexcept override { vel_.skip(periods); }

 private:
  JointControlParams p_;
  bool use_sat_;
  double inertia_;
  RobustFrictionLaw friction_;
  VelocityFilter vel_;
};

}  // namespace mrm::control
