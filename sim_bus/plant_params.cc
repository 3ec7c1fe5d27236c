// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/plant_params.h"

namespace mrm::sim {

MRM_DEFINE_PARAM_TABLE(true_friction_param_table, TrueFriction, MRM_TRUE_FRICTION_PARAMS)
MRM_DEFINE_PARAM_TABLE(joint_plant_param_table, JointPlantParams, MRM_JOINT_PLANT_PARAMS)
MRM_DEFINE_PARAM_TABLE(plant_param_table, PlantParams, MRM_PLANT_PARAMS)
MRM_DEFINE_PARAM_TABLE(friction_drift_param_table, FrictionDrift, MRM_FRICTION_DRIFT_PARAMS)
MRM_DEFINE_PARAM_TABLE(sensor_param_table, SensorParams, MRM_SENSOR_PARAMS)

}  // namespace mrm::sim
