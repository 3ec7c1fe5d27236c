// SPDX-License-Identifier: Apache-2.0
// What one control cycle of the bench looked like, per joint: the TRUE states
// of the simulated plant (metrics are computed on these), the desired values,
// the applied torque and what the controller reported. Produced by the
// in-process runner and by mrm-sim alike, consumed by the CSV writer and the
// metrics, so both paths write the same files.
#pragma once

#include "firmware/interaction/contact_monitor.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

struct JointCycle {
  double q = 0.0, q_des = 0.0;        // rad
  double qdot = 0.0, qdot_des = 0.0;  // rad/s
  double tau_nm = 0.0;                // applied motor torque over the coming period
  double tau_sensor_nm = 0.0;         // measured (what the controller got)
  double encoder_rad = 0.0;           // measured: the encoder's reading q
  double x3 = 0.0;                    // ESO disturbance estimate (0 for baselines / unknown)
  double disturbance_nm = 0.0;        // injected human-contact torque at t
  bool saturated = false;
  // The joint's contact monitor after this cycle (firmware/interaction), and
  // the yielding policy's blend weight (0: the law's torque, 1: compliant).
  interaction::ContactReport contact{};
  double yield_weight = 0.0;
};

struct CycleRecord {
  double t = 0.0;
  int n = 0;
  JointCycle joint[kMaxJoints];
};

}  // namespace mrm::sim
