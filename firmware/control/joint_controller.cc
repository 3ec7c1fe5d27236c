// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/joint_controller.h"

#include <cstring>
#include <initializer_list>

namespace mrm::control {}  // namespace mrm::control
