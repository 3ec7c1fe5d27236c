#include "sim_bus/plant_params.h"

namespace mrm::sim {

// MRM_PARAM_INFO names its struct T: one scope per table.
namespace friction_table {
using T = TrueFriction;
constexpr control::ParamInfo<T> kTable[] = {MRM_TRUE_FRICTION_PARAMS(MRM_PARAM_INFO)};
}  // namespace friction_table
namespace joint_table {
using T = JointPlantParams;
constexpr control::ParamInfo<T> kTable[] = {MRM_JOINT_PLANT_PARAMS(MRM_PARAM_INFO)};
}  // namespace joint_table
namespace plant_table {
using T = PlantParams;
constexpr control::ParamInfo<T> kTable[] = {MRM_PLANT_PARAMS(MRM_PARAM_INFO)};
}  // namespace plant_table
namespace sensor_table {
using T = SensorParams;
constexpr control::ParamInfo<T> kTable[] = {MRM_SENSOR_PARAMS(MRM_PARAM_INFO)};
}  // namespace sensor_table

template <typename T, size_t N>
const control::ParamInfo<T>* table(const control::ParamInfo<T> (&t)[N], size_t* count) {
  *count = N;
  return t;
}

const control::ParamInfo<TrueFriction>* true_friction_param_table(size_t* count) noexcept {
  return table(friction_table::kTable, count);
}
const control::ParamInfo<JointPlantParams>* joint_plant_param_table(size_t* count) noexcept {
  return table(joint_table::kTable, count);
}
const control::ParamInfo<PlantParams>* plant_param_table(size_t* count) noexcept {
  return table(plant_table::kTable, count);
}
const control::ParamInfo<SensorParams>* sensor_param_table(size_t* count) noexcept {
  return table(sensor_table::kTable, count);
}

}  // namespace mrm::sim
