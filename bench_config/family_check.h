// SPDX-License-Identifier: Apache-2.0
// A joint's gains checked before they are deployed: the firmware's own rules,
// then the linearised loop's margins on every arm the module can be built
// into (carried inertia 0..60 Im gamma^2, friction estimates off by 30 %:
// docs/loop-analysis.md). For the tools that check a configuration; the
// deployed programs run only the firmware's rules.
#pragma once

#include <string>

#include "firmware/control/joint_params.h"

namespace mrm::config {

// "" when valid, else what fails and where in the family.
std::string validate_joint_control(const control::JointControlParams& p,
                                   bool family_margins = true);

}  // namespace mrm::config
