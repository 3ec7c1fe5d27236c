// SPDX-License-Identifier: Apache-2.0
// The joint module in its identification mode (identification_mode.h): entry
// and one cycle.
#include "firmware/module/joint_module.h"

namespace mrm::module {

void JointModule::start_identification() noexcept {
  // Refused without a measured angle: the excitation is relative to it.
  if (!have_sample_ || !state_.enter_identification()) return;
  identification_.start(sample_.q_rad);
  send_heartbeat();
}

// HARD-REAL-TIME.
void JointModule::hrt_run_identification() noexcept {
  const IdentificationOutput o = identification_.hrt_step(sample_.q_rad);
  if (o.fault != FaultCode::kNone) {
    enter_fault(o.fault, 1);  // detail 1: the identification limit
    send_command(0.0, false);
    return;
  }
  if (o.timed_out) {
    send_command(0.0, false);
    enter_preop();
    return;
  }
  if (o.saturated) active_limits_ |= static_cast<uint8_t>(ActiveLimit::kTorque);
  send_command(o.tau_nm, true);
}

}  // namespace mrm::module
