// SPDX-License-Identifier: Apache-2.0
// The motor torque limit and the report of which limit is active. The clip
// itself is math.h's clip(); this names the rule in one place.
#pragma once

#include "firmware/control/math.h"

namespace mrm::control {

struct TorqueLimitResult {
  double tau_nm;
  int active_dir;  // +1 clipped high, -1 clipped low, 0 inside
};

inline TorqueLimitResult apply_torque_limit(double tau_nm, double tau_max_nm) noexcept {
  const int dir = (tau_nm > tau_max_nm) ? 1 : ((tau_nm < -tau_max_nm) ? -1 : 0);
  return {clip(tau_nm, tau_max_nm), dir};
}

}  // namespace mrm::control
