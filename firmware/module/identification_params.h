// SPDX-License-Identifier: Apache-2.0
// The identification mode's settings (identification_mode.h), declared once
// (param_table.h): the limits the user gives the excitation and the safe
// identification controller's bandwidth. The excitation stays inside 80 % of
// each limit; crossing one latches the position or velocity fault.
#pragma once

#include <cstddef>

#include "firmware/control/param_table.h"

// clang-format off
#define MRM_IDENTIFICATION_PARAMS(X, E)                                                          \
  X(span_rad,              1.6,   1e-3, 10.0, "rad",   "|q - q0| beyond this (q0: the angle at entry): position-limit fault") \
  X(velocity_max_rad_s,    2.0,   1e-3, 100., "rad/s", "|v| beyond this: velocity-limit fault") \
  X(torque_max_nm,         0.4,   1e-4, 100., "Nm",    "motor torque limit of the identification controller") \
  X(velocity_min_rad_s,    4e-3,  1e-5, 1.0,  "rad/s", "slowest constant-velocity sweep (the stiction zone)") \
  X(velocity_levels,       10.0,  2.0,  16.0, "1",     "constant-velocity sweeps, log spaced, each both ways") \
  X(sweep_hold_s,          1.2,   0.05, 60.0, "s",     "constant-velocity time of a sweep (shorter where the span ends it)") \
  X(sweep_accel_rad_s2,    8.0,   0.01, 1e3,  "rad/s^2", "acceleration between sweeps") \
  X(multisine_s,           6.0,   0.5,  600., "s",     "multi-sine time per joint and posture") \
  X(postures,              3.0,   1.0,  3.0,  "1",     "postures of the multi-sine: 0, then +-span/2 on every joint") \
  X(bandwidth_rad_s,       40.0,  1.0,  1e3,  "rad/s", "PID bandwidth of the identification controller (on 2 Im gamma)") \
  X(timeout_s,             0.0,   0.0,  1e5,  "s",     "back to pre-operational after this long (0: the excitation's length + 5 s)")
// clang-format on

namespace mrm::module {

// Set by the master's tool (mrm-lab identify's flags) in the joint's config.
struct IdentificationParams {
  MRM_PARAM_MEMBERS(MRM_IDENTIFICATION_PARAMS)
};

const control::ParamInfo<IdentificationParams>* identification_param_table(size_t* count) noexcept;

// The settings a user gives on a program's command line (--span, --velocity-max,
// --torque-max, the excitation's shape; prefix "identify-" where the
// program has other flags): flag, table key.
inline const char* const kIdentificationFlags[][2] = {{"span", "span_rad"},
                                                      {"velocity-max", "velocity_max_rad_s"},
                                                      {"torque-max", "torque_max_nm"},
                                                      {"velocity-min", "velocity_min_rad_s"},
                                                      {"velocity-levels", "velocity_levels"},
                                                      {"sweep-hold", "sweep_hold_s"},
                                                      {"multisine", "multisine_s"},
                                                      {"postures", "postures"}};

}  // namespace mrm::module
