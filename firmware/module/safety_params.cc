// SPDX-License-Identifier: Apache-2.0
#include "firmware/module/safety_params.h"

namespace mrm::module {

MRM_DEFINE_PARAM_TABLE(safety_param_table, SafetyParams, MRM_JOINT_SAFETY_PARAMS)

}  // namespace mrm::module
