#include "firmware/module/safety_params.h"

namespace mrm::module {

namespace {
using T = SafetyParams;
constexpr control::ParamInfo<T> kTable[] = {MRM_JOINT_SAFETY_PARAMS(MRM_PARAM_INFO)};
}  // namespace

const control::ParamInfo<SafetyParams>* safety_param_table(size_t* count) noexcept {
  *count = sizeof(kTable) / sizeof(kTable[0]);
  return kTable;
}

}  // namespace mrm::module
