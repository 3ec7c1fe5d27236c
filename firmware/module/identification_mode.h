// SPDX-License-Identifier: Apache-2.0
// The joint's identification mode: told to enter it (NMT enter_identification,
// accepted in pre-operational only, with a sample and no fault), the joint
// runs the excitation (excitation.h) around the angle it had at entry under a
// plain PID loop instead of the law, inside the user's limits
// (identification_params.h). Crossing the span or the velocity limit latches
// the position / velocity fault (the joint's safe state: the fallback); the
// torque is clipped to torque_max. After the excitation the joint holds its
// entry angle; after timeout_s it goes back to pre-operational by itself.
// The PID's gains come from the declared rotor and gear only (2 Im gamma, the
// carried link unknown): identification must not need what it identifies.
// HARD-REAL-TIME: hrt_step, no heap.
#pragma once

#include <cstdint>  // before velocity_filter.h, which uses uint32_t

#include "firmware/control/joint_params.h"
#include "firmware/control/velocity_filter.h"
#include "firmware/module/excitation.h"
#include "firmware/protocol/enums.h"

namespace mrm::module {

struct IdentificationOutput {
  double tau_nm = 0.0;
  bool saturated = false;
  FaultCode fault = FaultCode::kNone;  // a limit crossed
  bool timed_out = false;
};

class IdentificationMode {
 public:
  void configure(const IdentificationParams& p, const control::JointControlParams& c, int joint,
                 int joints) noexcept;
  // Entry at angle q0, time 0.
  void start(double q0) noexcept;
  IdentificationOutput hrt_step(double q) noexcept;
  double duration_s() const noexcept { return excitation_.duration_s(); }

 private:
  IdentificationParams p_;
  Excitation excitation_;
  control::VelocityFilter vel_;
  double h_ = 1e-3, inertia_ = 0.0, kp_ = 0.0, kd_ = 0.0, ki_ = 0.0, timeout_ = 0.0;
  double q0_ = 0.0, t_ = 0.0, integral_ = 0.0;
};

}  // namespace mrm::module
