// SPDX-License-Identifier: Apache-2.0
// Drives a JointModule in lock-step with the simulator: the joint's clock is
// the SYNC frame. A cycle runs when its valid sensor frame arrives, or on held
// data once safety.sensor_deadline_s has passed since the SYNC; no SYNC for
// safety.sync_timeout_s is a fault (the bench master is gone).
#pragma once

#include <atomic>

#include "firmware/module/joint_module.h"
#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"
#include "runtime/telemetry.h"

namespace mrm::runtime {

struct DriverStats {
  uint64_t frames = 0;
  uint64_t rx_errors = 0;
};

// Runs until *stop becomes true. Telemetry may be null.
DriverStats hrt_run_lockstep(module::JointModule* m, CanPort* port, Clock* clock,
                             const module::SafetyParams& safety, TelemetryLogger* telemetry,
                             const std::atomic<bool>* stop);

}  // namespace mrm::runtime
