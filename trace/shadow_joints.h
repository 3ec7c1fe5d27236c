// SPDX-License-Identifier: Apache-2.0
// What the wire does not carry, by re-running each joint's firmware on the
// bus's frames: a module::JointModule per joint (the configuration mrm-joint
// runs: arm::joint_module_config for the situation and controller) is fed the
// frames the joint receives (NMT, SYNC, its own SENSOR) in bus order, as
// `mrm-trace resim` does. Each cycle it runs gives the law's inner signals:
// tracking error e and edot, the velocity estimate, the ESO's states x1..x3
// (x3: the disturbance estimate), the sliding variable, the friction
// feed-forward, the torque before and after its limit. Each is published
// when the joint's own COMMAND for that cycle is on the bus, with in_step:
// whether the shadow's COMMAND frame equals it byte for byte. While in_step,
// the signals are the joint's own (the firmware is deterministic); a joint
// that ran a cycle on held data (its sensor deadline) or was restarted makes
// the shadow diverge, and in_step says so rather than hiding it.
//
// Not for the real-time path: allocates.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "arm_config/arm_config.h"
#include "firmware/control/joint_controller.h"
#include "firmware/ports/can_frame.h"

namespace mrm::trace {

inline constexpr const char* kShadowKind = "shadow";
inline constexpr const char* kShadowSchemaName = "mrm.Shadow";

class ShadowJoints {
 public:
  ShadowJoints(const arm::ArmConfig& arm, const arm::Situation& situation,
               control::ControllerKind controller);
  ~ShadowJoints();

  struct Message {
    uint8_t node;
    std::string json;
  };
  // One bus frame; appends the messages it completes (a COMMAND of a joint
  // whose shadow ran that cycle) to *out.
  void feed(const CanFrame& f, std::vector<Message>* out);
  int joints() const { return static_cast<int>(joints_.size()); }
  uint64_t in_step() const { return in_step_; }
  uint64_t diverged() const { return diverged_; }

  static const std::string& schema();

 private:
  struct Joint;
  void after_input(Joint* j);
  std::vector<std::unique_ptr<Joint>> joints_;
  uint64_t in_step_ = 0, diverged_ = 0;
};

}  // namespace mrm::trace
