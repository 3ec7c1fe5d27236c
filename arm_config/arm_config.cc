// SPDX-License-Identifier: Apache-2.0
#include "arm_config/arm_config.h"

namespace mrm::arm {

control::SineTrajectory joint_trajectory(const ArmConfig& arm, const Situation& sit, int i) {
  const ArmJoint& j = arm.joints[i];
  const auto& terms = sit.trajectories[j.trajectory_of_joint - 1];
  control::SineTrajectory t;
  t.set(terms.data(), static_cast<int>(terms.size()), j.trajectory_scale);
  return t;
}

module::JointModuleConfig joint_module_config(const ArmConfig& arm, const Situation& sit, int i,
                                              control::ControllerKind kind) {
  module::JointModuleConfig c;
  c.node = static_cast<uint8_t>(i + 1);
  c.control = arm.control.at(sit.condition)[i];
  c.kind = kind;
  c.trajectory = joint_trajectory(arm, sit, i);
  c.safety = arm.safety;
  c.interaction = arm.joints[i].interaction;
  c.format = arm.bus.format;
  if (arm.bus.authenticate) {
    // In one process (the bench, the lab) the joints take their keys from the
    // master's record; mrm-joint reads its own file (--key-file).
    std::string error;
    c.authenticate = true;
    c.keys_valid = joint_keys(arm.bus.keys, arm.bus.key_file, i + 1, &c.keys, &error);
  }
  return c;
}

}  // namespace mrm::arm

namespace mrm::arm {

MRM_DEFINE_PARAM_TABLE(arm_param_table, ArmConfig, MRM_ARM_PARAMS)
MRM_DEFINE_PARAM_TABLE(arm_joint_param_table, ArmJoint, MRM_ARM_JOINT_PARAMS)
MRM_DEFINE_PARAM_TABLE(bus_param_table, BusPlan, MRM_BUS_PARAMS)
MRM_DEFINE_PARAM_TABLE(situation_param_table, Situation, MRM_SITUATION_PARAMS)
MRM_DEFINE_PARAM_TABLE(sine_term_param_table, control::SineTerm, MRM_SINE_TERM_PARAMS)

}  // namespace mrm::arm
