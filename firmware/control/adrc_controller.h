// SPDX-License-Identifier: Apache-2.0
// The merged per-joint law of docs/control-law.md (steps 1-8): joint-torque
// feedback, model and robust friction compensation with uncertainty
// decomposition, the nonsingular terminal sliding mode and the linear ESO.
// The paper's (13)+(27)+(35) -> (36) sums three whole controllers (torque
// feedback x3, friction x2, feed-forward x3, flipped k s sign); this is the
// single consistent law instead. See firmware/DEVIATIONS.md, term by term.
#pragma once

#include "firmware/control/elastic_sensing.h"
#include "firmware/control/friction_scale_observer.h"
#include "firmware/control/joint_controller.h"
#include "firmware/control/joint_params.h"
#include "firmware/control/linear_eso.h"
#include "firmware/control/robust_friction_law.h"
#include "firmware/control/terminal_sliding_mode.h"
#include "firmware/control/torque_feedback.h"
#include "firmware/control/velocity_filter.h"

namespace mrm::control {

class AdrcController final : public JointController {
 public:
  explicit AdrcController(const JointControlParams& p) noexcept;
  void reset(const JointMeasurement& m, const JointReference& r) noexcept override;
  ControlOutput hrt_step(const JointMeasurement& m, const JointReference& r) noexcept override;
  void hrt_coast(uint32_t periods) noexcept override;
  void hrt_applied_instead(double tau_nm) noexcept override;

  const LinearEso& eso() const noexcept { return eso_; }
  const AdaptiveFrictionIntegral& adaptation() const noexcept { return friction_.adaptation(); }
  const FrictionScaleObserver& friction_scale() const noexcept { return fscale_; }

 private:
  JointControlParams p_;
  double inertia_;  // J = Im gamma [kg m^2 / rad... motor-side torque per link acceleration]
  double b0_;       // 1 / J
  TerminalSlidingMode tsm_;  // r = q / p, delta
  RobustFrictionLaw friction_;
  FrictionScaleObserver fscale_;
  LinearEso eso_;
  VelocityFilter vel_;
  TorqueFeedback torque_fb_;
  ElasticSensing elastic_;  // rotor and position from the module's declaration
  double elapsed_s_ = 0.0;
  double tau_sensed_prev_ = 0.0;  // tau_s / gamma the ESO assumed for the last interval [Nm]
  double u_e_prev_ = 0.0;         // the ESO's known input of the last step [rad/s^2]
  double tau_a_prev_ = 0.0;       // the applied torque that input assumed [Nm]
};

}  // namespace mrm::control
