// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/joint_params.h"

#include <cstring>

namespace mrm::control {

MRM_DEFINE_PARAM_TABLE(joint_control_param_table, JointControlParams, MRM_JOINT_CONTROL_PARAMS)

#define MRM_PARAM_NAME(name, ...) #name,
bool joint_control_param_optional(const char* name) noexcept {
  static constexpr const char* kOptional[] = {
      MRM_JOINT_MODULE_DECLARATION(MRM_PARAM_NAME, MRM_PARAM_NAME)};
  for (const char* o : kOptional) {
    if (std::strcmp(o, name) == 0) return true;
  }
  return false;
}
#undef MRM_PARAM_NAME

}  // namespace mrm::control
