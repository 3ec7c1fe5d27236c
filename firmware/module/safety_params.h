// SPDX-License-Identifier: Apache-2.0
// The joint module's supervision parameters, declared once (param_table.h):
// loaded from the bench file's `safety` section, listed by `mrm-lab params`.
#pragma once

#include <cstddef>

#include "firmware/control/param_table.h"

namespace mrm::module {
// clang-format off
#define MRM_FALLBACK_MODES(C)        \
  C(kZeroTorque, "zero_torque")      \
  C(kDamping,    "damping")
// clang-format on
MRM_PARAM_ENUM(FallbackMode, MRM_FALLBACK_MODES)
}  // namespace mrm::module

// clang-format off
#define MRM_JOINT_SAFETY_PARAMS(X, E)                                                            \
  X(sensor_fault_cycles,      3.0,   1.0, 10000., "cycles", "missing/invalid sensor cycles before the fault (N)") \
  X(frozen_sensor_cycles,     50.0,  0.0, 1e5,   "samples", "torque reading bit-identical in this many valid samples: sensor-frozen fault (0: off; needs sensor noise of 1 count or more, frozen_sensor_check.h)") \
  E(fallback_mode,            FallbackMode, kZeroTorque, "fault reaction: zero torque, or damping with a torque cap") \
  X(fallback_damping_nms_per_rad, 5e-3, 0.0, 1.0, "Nm*s/rad", "damping fallback gain (motor torque per link rad/s)") \
  X(fallback_torque_cap_nm,   0.05,  0.0,  10.0,  "Nm",     "damping fallback torque cap") \
  X(position_limit_rad,       3.2,   0.0,  64.0,  "rad",    "|q| beyond this: position-limit fault") \
  X(position_warn_rad,        3.0,   0.0,  64.0,  "rad",    "|q| beyond this: position limit reported active") \
  X(velocity_limit_rad_s,     3.0,   0.0,  1e3,   "rad/s",  "|v| beyond this: velocity-limit fault") \
  X(velocity_warn_rad_s,      2.0,   0.0,  1e3,   "rad/s",  "|v| beyond this: velocity limit reported active") \
  X(sync_timeout_s,           0.5,   1e-3, 60.0,  "s",      "no SYNC for this long (lock-step): SYNC-lost fault") \
  X(sensor_deadline_s,        0.02,  1e-5, 10.0,  "s",      "lock-step: after SYNC, hold last data if no valid sensor frame by then") \
  X(status_every_cycles,      100.0, 1.0,  1e5,   "cycles", "period of STATUS and heartbeat frames")
// clang-format on

namespace mrm::module {

struct SafetyParams {
  MRM_PARAM_MEMBERS(MRM_JOINT_SAFETY_PARAMS)
};

const control::ParamInfo<SafetyParams>* safety_param_table(size_t* count) noexcept;

}  // namespace mrm::module
