// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/joint_params.h"

namespace mrm::control {

MRM_DEFINE_PARAM_TABLE(joint_control_param_table, JointControlParams, MRM_JOINT_CONTROL_PARAMS)

}  // namespace mrm::control
