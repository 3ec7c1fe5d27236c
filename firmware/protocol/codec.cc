// SPDX-License-Identifier: Apache-2.0
#include "firmware/protocol/codec.h"

#include "firmware/protocol/codec_fields.h"

namespace mrm {
using namespace codec_detail;  // NOLINT: the codec's own internals

bool is_bus_frame(const CanFrame& f, BusFormat fmt) noexcept {
  return (f.flags & kFormatFlags) == flags_for(fmt);
}

// ---- ids ---------------------------------------------------------------------

uint32_t sensor_id(uint8_t node) noexcept { return kSensorBase + node; }
uint32_t command_id(uint8_t node) noexcept { return kCommandBase + node; }
uint32_t status_id(uint8_t node) noexcept { return kStatusBase + node; }
uint32_t emcy_id(uint8_t node) noexcept { return kEmcyBase + node; }
uint32_t heartbeat_id(uint8_t node) noexcept { return kHeartbeatBase + node; }
uint32_t motor_id(uint8_t node) noexcept { return kMotor.base_id + node; }
uint32_t contact_id(uint8_t node) noexcept { return kContact.base_id + node; }

FrameKind classify(uint32_t id) noexcept {
  FrameKind k;
  if (id == kNmtId) {
    k.type = MessageType::kNmt;
    return k;
  }
  if (id == kSyncId) {
    k.type = MessageType::kSync;
    return k;
  }
  struct Range {
    uint32_t base;
    MessageType type;
  };
  static constexpr Range kRanges[] = {
      {kEmcyBase, MessageType::kEmcy},           {kSensorBase, MessageType::kSensor},
      {kCommandBase, MessageType::kCommand},     {kStatusBase, MessageType::kStatus},
      {kHeartbeatBase, MessageType::kHeartbeat}, {kMotor.base_id, MessageType::kMotor},
      {kContact.base_id, MessageType::kContact}};
  for (const Range& r : kRanges) {
    if (id > r.base && id <= r.base + kMaxNode) {
      k.type = r.type;
      k.node = static_cast<uint8_t>(id - r.base);
      return k;
    }
  }
  return k;
}

// ---- NMT ---------------------------------------------------------------------

EncodeResult encode_nmt(const NmtMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  if (!is_valid_nmt_command(static_cast<uint8_t>(in.command)) || in.node > kMaxNode) {
    return EncodeResult::kBadField;
  }
  CanFrame f = begin(kNmtId, kNmt, fmt);
  put(f.data, kNmtCommand, static_cast<uint8_t>(in.command));
  put(f.data, kNmtNode, in.node);
  return finish(f, false, out);
}

DecodeResult decode_nmt(const CanFrame& f, NmtMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_fixed_frame(f, kNmt, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t cmd = static_cast<uint8_t>(get(f.data, kNmtCommand));
  const uint8_t node = static_cast<uint8_t>(get(f.data, kNmtNode));
  if (!is_valid_nmt_command(cmd) || node > kMaxNode) return DecodeResult::kBadField;
  out->command = static_cast<NmtCommand>(cmd);
  out->node = node;
  return DecodeResult::kOk;
}

// ---- SYNC --------------------------------------------------------------------

EncodeResult encode_sync(const SyncMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  CanFrame f = begin(kSyncId, kSync, fmt);
  put(f.data, kSyncCounter, in.counter);
  return finish(f, false, out);
}

DecodeResult decode_sync(const CanFrame& f, SyncMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_fixed_frame(f, kSync, fmt);
  if (r != DecodeResult::kOk) return r;
  out->counter = static_cast<uint32_t>(get(f.data, kSyncCounter));
  return DecodeResult::kOk;
}

// ---- SENSOR ------------------------------------------------------------------

EncodeResult encode_sensor(uint8_t node, const SensorMsg& in, CanFrame* out,
                           BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (in.alive > kAliveMax) return EncodeResult::kBadField;
  const Quantized pos = quantize_position(in.position_rad);
  const Quantized tau = quantize_joint_torque(in.joint_torque_nm);
  if (pos.status == QuantStatus::kNotFinite || tau.status == QuantStatus::kNotFinite) {
    return EncodeResult::kNotFinite;
  }
  CanFrame f = begin(sensor_id(node), kSensor, fmt);
  put(f.data, kSensorPosition, pos.counts);
  put(f.data, kSensorTorque, tau.counts);
  put(f.data, kSensorCycle, in.cycle);
  put(f.data, kSensorAlive, in.alive);
  put(f.data, kSensorEncoderFault, in.encoder_fault);
  put(f.data, kSensorTorqueSensorFault, in.torque_sensor_fault);
  put(f.data, kSensorAmpWatchdog, in.amp_watchdog);
  seal(&f, kSensorCrcByte);
  return finish(f, pos.status == QuantStatus::kSaturated || tau.status == QuantStatus::kSaturated,
                out);
}

DecodeResult decode_sensor(const CanFrame& f, uint8_t node, SensorMsg* out,
                           BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kSensor, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kSensorCrcByte)) return DecodeResult::kBadCrc;
  const int32_t pos = static_cast<int32_t>(get(f.data, kSensorPosition));
  const int32_t tau = static_cast<int32_t>(get(f.data, kSensorTorque));
  if (pos < kPositionMinCounts || tau < kJointTorqueMinCounts ||
      (f.data[kSensorAliveByte] & kSensorFlagReserved)) {
    return DecodeResult::kBadField;
  }
  out->position_rad = counts_to_position(pos);
  out->joint_torque_nm = counts_to_joint_torque(tau);
  out->cycle = static_cast<uint8_t>(get(f.data, kSensorCycle));
  out->alive = get(f.data, kSensorAlive);
  out->encoder_fault = get(f.data, kSensorEncoderFault) != 0;
  out->torque_sensor_fault = get(f.data, kSensorTorqueSensorFault) != 0;
  out->amp_watchdog = get(f.data, kSensorAmpWatchdog) != 0;
  return DecodeResult::kOk;
}

// ---- COMMAND -----------------------------------------------------------------

EncodeResult encode_command(uint8_t node, const CommandMsg& in, CanFrame* out,
                            BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (in.alive > kAliveMax) return EncodeResult::kBadField;
  const Quantized tau = quantize_motor_torque(in.motor_torque_nm);
  if (tau.status == QuantStatus::kNotFinite) return EncodeResult::kNotFinite;
  CanFrame f = begin(command_id(node), kCommand, fmt);
  put(f.data, kCommandTorque, tau.counts);
  put(f.data, kCommandCycle, in.cycle);
  put(f.data, kCommandAlive, in.alive);
  put(f.data, kCommandTorqueEnable, in.torque_enable);
  seal(&f, kCommandCrcByte);
  return finish(f, tau.status == QuantStatus::kSaturated, out);
}

DecodeResult decode_command(const CanFrame& f, uint8_t node, CommandMsg* out,
                            BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kCommand, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kCommandCrcByte)) return DecodeResult::kBadCrc;
  const int32_t tau = static_cast<int32_t>(get(f.data, kCommandTorque));
  if (tau < kMotorTorqueMinCounts || (f.data[kCommandAliveByte] & kCommandFlagReserved)) {
    return DecodeResult::kBadField;
  }
  out->motor_torque_nm = counts_to_motor_torque(tau);
  out->cycle = static_cast<uint8_t>(get(f.data, kCommandCycle));
  out->alive = get(f.data, kCommandAlive);
  out->torque_enable = get(f.data, kCommandTorqueEnable) != 0;
  return DecodeResult::kOk;
}

}  // namespace mrm
