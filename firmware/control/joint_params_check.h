// SPDX-License-Identifier: Apache-2.0
// The checks a joint's controller parameters must pass before the law runs
// with them: each value in its declared range (joint_params.h), then the
// cross-parameter rules of the law (docs/control-law.md). In the firmware so
// that a joint module validates what it is given (from the host's config
// loader, or on the MCU from flash) with the same rules; the host's loader
// (arm_config/arm_loader) adds the family's loop margins, which need the
// loop analysis. No heap: the result names the parameter or quantity, its
// value and what must hold, all static text.
#pragma once

#include "firmware/control/joint_params.h"

namespace mrm::control {

enum class ParamRule : unsigned char {
  kOk,
  kRange,          // what: the parameter's name; value outside [min, max] of the table
  kTsmExponent,    // q/p must lie in (0.5, 1)
  kEsoBandwidth,   // omega0 h must be below 1
  kBoundaryLayer,  // b0 h (rho_f/eps_f + 3 rho_n/eps_n) must not exceed 0.5
};

struct ParamCheck {
  ParamRule rule = ParamRule::kOk;
  const char* what = "";         // the parameter or the quantity checked
  double value = 0.0;            // its value
  const char* requirement = "";  // what must hold, as text
  double min = 0.0, max = 0.0;   // kRange: the declared range
  bool ok() const noexcept { return rule == ParamRule::kOk; }
};

// The first failed check, or kOk.
ParamCheck check_joint_control(const JointControlParams& p) noexcept;

}  // namespace mrm::control
