// SPDX-License-Identifier: Apache-2.0
#include "trace/shadow_joints.h"

#include <cstdio>
#include <cstring>

#include "firmware/module/joint_module.h"
#include "firmware/ports/send_only_port.h"
#include "firmware/protocol/codec.h"

namespace mrm::trace {

namespace {
// Keeps the COMMAND frames the shadow module sends; drops the rest.
class CommandCapture final : public SendOnlyCanPort {
 public:
  explicit CommandCapture(uint8_t node) : id_(command_id(node)) {}
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    if (f.id == id_ && !(f.flags & CanFrame::kFlagExtended)) sent.push_back(f);
    return CanTxResult::kOk;
  }
  std::deque<CanFrame> sent;

 private:
  uint32_t id_;
};
}  // namespace

struct ShadowJoints::Joint {
  Joint(const module::JointModuleConfig& cfg, uint8_t n) : node(n), port(n), module(cfg, &port) {}
  uint8_t node;
  CommandCapture port;
  module::JointModule module;
  struct Cycle {
    uint32_t sync;
    control::ControlOutput out;
    CanFrame command;
  };
  std::deque<Cycle> pending;  // cycles run, awaiting the joint's COMMAND on the bus
};

ShadowJoints::ShadowJoints(const arm::ArmConfig& arm, const arm::Situation& situation,
                           control::ControllerKind controller) {
  for (int i = 0; i < arm.n(); ++i) {
    auto j = std::make_unique<Joint>(arm::joint_module_config(arm, situation, i, controller),
                                     static_cast<uint8_t>(i + 1));
    j->module.boot();
    j->port.sent.clear();
    joints_.push_back(std::move(j));
  }
}

ShadowJoints::~ShadowJoints() = default;

void ShadowJoints::after_input(Joint* j) {
  if (!j->module.cycle_ready()) return;
  j->module.hrt_run_cycle();
  if (j->port.sent.empty()) return;  // not operational: no COMMAND, nothing to pair
  j->pending.push_back({j->module.sync_cycle(), j->module.last_output(), j->port.sent.back()});
  j->port.sent.clear();
  if (j->pending.size() > 64) j->pending.pop_front();  // the joint never answered: forget
}

void ShadowJoints::feed(const CanFrame& f, std::vector<Message>* out) {
  const bool ours = is_bus_frame(f, BusFormat::kClassic) || is_bus_frame(f, BusFormat::kFd);
  if (!ours) return;
  const FrameKind k = classify(f.id);
  if (k.type == MessageType::kNmt || k.type == MessageType::kSync) {
    for (auto& j : joints_) {
      j->module.hrt_handle_frame(f);
      after_input(j.get());
    }
    return;
  }
  if (k.node < 1 || k.node > joints_.size()) return;
  Joint* j = joints_[k.node - 1].get();
  if (k.type == MessageType::kSensor) {
    j->module.hrt_handle_frame(f);
    after_input(j);
    return;
  }
  if (k.type != MessageType::kCommand || j->pending.empty()) return;
  const Joint::Cycle c = j->pending.front();
  j->pending.pop_front();
  const bool same = c.command.len == f.len && std::memcmp(c.command.data, f.data, f.len) == 0;
  (same ? in_step_ : diverged_) += 1;
  const control::ControlOutput& o = c.out;
  char b[640];
  std::snprintf(b, sizeof b,
                "{\"node\":%u,\"cycle\":%u,\"in_step\":%s,\"e\":%.17g,\"edot\":%.17g,"
                "\"velocity\":%.17g,\"x1\":%.17g,\"x2\":%.17g,\"x3\":%.17g,\"s\":%.17g,"
                "\"f_hat\":%.17g,\"tau_command\":%.17g,\"tau_applied\":%.17g,\"saturation\":%d}",
                j->node, c.sync, same ? "true" : "false", o.e, o.edot, o.velocity, o.x1, o.x2, o.x3,
                o.s, o.f_hat, o.tau_command_nm, o.tau_applied_nm, o.saturation_dir);
  out->push_back({j->node, b});
}

const std::string& ShadowJoints::schema() {
  static const std::string s =
      R"({"title":"mrm.Shadow","description":"The joint's firmware re-run on the bus's frames )"
      R"((NMT, SYNC, its SENSOR): the law's inner signals of one cycle; the joint's own while )"
      R"(in_step","type":"object","properties":{)"
      R"("node":{"type":"integer","minimum":1,"maximum":63},)"
      R"("cycle":{"type":"integer","minimum":0,"description":"SYNC counter of the cycle"},)"
      R"("in_step":{"type":"boolean","description":"the shadow's COMMAND equals the joint's"},)"
      R"("e":{"type":"number","description":"tracking error q - q_des [rad]"},)"
      R"("edot":{"type":"number","description":"velocity error [rad/s]"},)"
      R"("velocity":{"type":"number","description":"the law's velocity estimate [rad/s]"},)"
      R"("x1":{"type":"number","description":"ESO state 1: position [rad]"},)"
      R"("x2":{"type":"number","description":"ESO state 2: velocity [rad/s]"},)"
      R"("x3":{"type":"number","description":"ESO state 3: the lumped disturbance )"
      R"(estimate [rad/s^2]; 0 for the baselines"},)"
      R"("s":{"type":"number","description":"sliding variable"},)"
      R"("f_hat":{"type":"number","description":"friction feed-forward [Nm]"},)"
      R"("tau_command":{"type":"number","description":"torque before its limit [Nm]"},)"
      R"("tau_applied":{"type":"number","description":"torque sent to the amplifier [Nm]"},)"
      R"("saturation":{"type":"integer","minimum":-1,"maximum":1}},)"
      R"("required":["node","cycle","in_step","e","edot","velocity","x1","x2","x3","s","f_hat",)"
      R"("tau_command","tau_applied","saturation"],"additionalProperties":false})";
  return s;
}

}  // namespace mrm::trace
