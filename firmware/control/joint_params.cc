#include "firmware/control/joint_params.h"

namespace mrm::control {

namespace {
using T = JointControlParams;
constexpr ParamInfo<T> kTable[] = {MRM_JOINT_CONTROL_PARAMS(MRM_PARAM_INFO)};
}  // namespace

const ParamInfo<JointControlParams>* joint_control_param_table(size_t* count) noexcept {
  *count = sizeof(kTable) / sizeof(kTable[0]);
  return kTable;
}

}  // namespace mrm::control
