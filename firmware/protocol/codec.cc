// SPDX-License-Identifier: Apache-2.0
#include "firmware/protocol/codec.h"

#include "firmware/protocol/e2e.h"
#include "firmware/protocol/quantize.h"
#include "firmware/protocol/wire_format.h"

namespace mrm {
namespace {

using namespace wire;  // NOLINT: this file is the one place the layout is applied

constexpr uint8_t kFdFlags = CanFrame::kFlagFd | CanFrame::kFlagBrs;
constexpr uint8_t kFormatFlags =
    CanFrame::kFlagExtended | kFdFlags | CanFrame::kFlagRemote | CanFrame::kFlagError;

// The flags a data frame of this protocol carries on a bus of this format.
constexpr uint8_t flags_for(BusFormat fmt) { return fmt == BusFormat::kFd ? kFdFlags : 0; }

// ---- the fields, where the wire table puts them ------------------------------
// Little endian, as wide as the table says; signed fields in two's complement
// via unsigned arithmetic (no implementation-defined shifts).
void put(uint8_t* d, ByteField f, int64_t raw) {
  const uint64_t u = static_cast<uint64_t>(raw);
  for (uint8_t i = 0; i < f.bytes; ++i) d[f.byte + i] = static_cast<uint8_t>(u >> (8 * i));
}
int64_t get(const uint8_t* d, ByteField f) {
  uint64_t u = 0;
  for (uint8_t i = 0; i < f.bytes; ++i) u |= static_cast<uint64_t>(d[f.byte + i]) << (8 * i);
  const uint64_t sign = uint64_t{1} << (8 * f.bytes - 1);
  return f.is_signed && (u & sign) ? static_cast<int64_t>(u) - static_cast<int64_t>(2 * sign)
                                   : static_cast<int64_t>(u);
}
void put(uint8_t* d, BitField f, uint32_t raw) {
  d[f.byte] = static_cast<uint8_t>((d[f.byte] & ~f.mask) | ((raw << f.shift) & f.mask));
}
uint8_t get(const uint8_t* d, BitField f) {
  return static_cast<uint8_t>((d[f.byte] & f.mask) >> f.shift);
}

// A count as the field carries it: at most its largest raw value (*sat set).
uint32_t saturated(ByteField f, uint32_t v, bool* sat) {
  if (v > f.max_raw) {
    *sat = true;
    return f.max_raw;
  }
  return v;
}

// The signals the codec reads and writes, looked up once at compile time.
constexpr ByteField kNmtCommand = byte_field("NMT", "Command");
constexpr ByteField kNmtNode = byte_field("NMT", "Node");
constexpr ByteField kSyncCounter = byte_field("SYNC", "Counter");
constexpr ByteField kSensorPosition = byte_field("SENSOR", "Position");
constexpr ByteField kSensorTorque = byte_field("SENSOR", "JointTorque");
constexpr ByteField kSensorCycle = byte_field("SENSOR", "Cycle");
constexpr BitField kSensorAlive = bit_field("SENSOR", "AliveCounter");
constexpr BitField kSensorEncoderFault = bit_field("SENSOR", "EncoderFault");
constexpr BitField kSensorTorqueSensorFault = bit_field("SENSOR", "TorqueSensorFault");
constexpr BitField kSensorAmpWatchdog = bit_field("SENSOR", "AmpWatchdog");
constexpr ByteField kCommandTorque = byte_field("COMMAND", "MotorTorque");
constexpr ByteField kCommandCycle = byte_field("COMMAND", "Cycle");
constexpr BitField kCommandAlive = bit_field("COMMAND", "AliveCounter");
constexpr BitField kCommandTorqueEnable = bit_field("COMMAND", "TorqueEnable");
constexpr BitField kStatusPage = bit_field("STATUS", "Page");
constexpr BitField kStatusAlive = bit_field("STATUS", "AliveCounter");
constexpr ByteField kStatusDriveState = byte_field("STATUS", "DriveState");
constexpr ByteField kStatusFaultCode = byte_field("STATUS", "FaultCode");
constexpr ByteField kStatusMissedCycles = byte_field("STATUS", "MissedCycles");
constexpr ByteField kStatusRejectedFrames = byte_field("STATUS", "RejectedFrames");
constexpr ByteField kStatusWakeP99 = byte_field("STATUS", "WakeLatencyP99");
constexpr ByteField kStatusWakeMax = byte_field("STATUS", "WakeLatencyMax");
constexpr ByteField kStatusComputeMax = byte_field("STATUS", "ComputeMax");
constexpr ByteField kEmcyErrorCode = byte_field("EMCY", "ErrorCode");
constexpr ByteField kEmcyErrorRegister = byte_field("EMCY", "ErrorRegister");
constexpr ByteField kEmcyFaultCode = byte_field("EMCY", "FaultCode");
constexpr ByteField kEmcyCycle = byte_field("EMCY", "Cycle");
constexpr ByteField kEmcyDetail = byte_field("EMCY", "Detail");
constexpr ByteField kHeartbeatState = byte_field("HEARTBEAT", "NmtState");

// What the frame checks take of a message's row: its COB-ID (base) and its
// lengths. Values, not the row: the table with its names and comments stays
// out of the firmware image whatever the compiler inlines.
struct Shape {
  uint32_t base_id;
  uint8_t dlc;
  uint8_t fd_dlc;
};
constexpr Shape shape_of(const char* name) {
  const Message& m = message(name);
  return {m.base_id, m.dlc, m.fd_dlc};
}
constexpr Shape kNmt = shape_of("NMT");
constexpr Shape kSync = shape_of("SYNC");
constexpr Shape kSensor = shape_of("SENSOR");
constexpr Shape kCommand = shape_of("COMMAND");
constexpr Shape kStatus = shape_of("STATUS");
constexpr Shape kEmcy = shape_of("EMCY");
constexpr Shape kHeartbeat = shape_of("HEARTBEAT");
constexpr uint8_t len_for(Shape m, BusFormat fmt) {
  return fmt == BusFormat::kFd ? m.fd_dlc : m.dlc;
}

// Starts a data frame of message `m` in the bus's format.
CanFrame begin(uint32_t id, Shape m, BusFormat fmt) {
  CanFrame f;
  f.id = id;
  f.len = len_for(m, fmt);
  f.flags = flags_for(fmt);
  return f;
}

void seal(CanFrame* f, uint8_t crc_byte) { f->data[crc_byte] = e2e_crc(f->id, f->data, crc_byte); }

EncodeResult finish(const CanFrame& f, bool saturated, CanFrame* out) {
  *out = f;
  return saturated ? EncodeResult::kSaturated : EncodeResult::kOk;
}

// Format, id, node and length, for a per-node message with COB-ID base + node.
DecodeResult check_node_frame(const CanFrame& f, Shape m, uint8_t node, BusFormat fmt) {
  const uint32_t base = m.base_id;
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id <= base || f.id > base + kMaxNode) return DecodeResult::kWrongId;
  if (!is_valid_node(node) || f.id != base + node) return DecodeResult::kWrongNode;
  if (f.len != len_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

DecodeResult check_fixed_frame(const CanFrame& f, Shape m, BusFormat fmt) {
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id != m.base_id) return DecodeResult::kWrongId;
  if (f.len != len_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

bool crc_ok(const CanFrame& f, uint8_t crc_byte) {
  return f.data[crc_byte] == e2e_crc(f.id, f.data, crc_byte);
}

}  // namespace

bool is_bus_frame(const CanFrame& f, BusFormat fmt) noexcept {
  return (f.flags & kFormatFlags) == flags_for(fmt);
}

// ---- ids ---------------------------------------------------------------------

uint32_t sensor_id(uint8_t node) noexcept { return kSensorBase + node; }
uint32_t command_id(uint8_t node) noexcept { return kCommandBase + node; }
uint32_t status_id(uint8_t node) noexcept { return kStatusBase + node; }
uint32_t emcy_id(uint8_t node) noexcept { return kEmcyBase + node; }
uint32_t heartbeat_id(uint8_t node) noexcept { return kHeartbeatBase + node; }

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
  static constexpr Range kRanges[] = {{kEmcyBase, MessageType::kEmcy},
                                      {kSensorBase, MessageType::kSensor},
                                      {kCommandBase, MessageType::kCommand},
                                      {kStatusBase, MessageType::kStatus},
                                      {kHeartbeatBase, MessageType::kHeartbeat}};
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

// ---- STATUS ------------------------------------------------------------------

EncodeResult encode_status(uint8_t node, const StatusMsg& in, CanFrame* out,
                           BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  const uint8_t page = static_cast<uint8_t>(in.page);
  if (in.alive > kAliveMax || page >= kStatusPageCount) return EncodeResult::kBadField;
  bool sat = false;
  CanFrame f = begin(status_id(node), kStatus, fmt);
  if (in.page == StatusPage::kDrive) {
    const StatusDrive& d = in.drive;
    if (!is_valid_drive_state(static_cast<uint8_t>(d.state)) ||
        !is_valid_fault_code(static_cast<uint8_t>(d.fault)) ||
        (d.active_limits & ~kStatusActiveLimitsMask)) {
      return EncodeResult::kBadField;
    }
    put(f.data, kStatusDriveState, static_cast<uint8_t>(d.state));
    put(f.data, kStatusFaultCode, static_cast<uint8_t>(d.fault));
    f.data[kStatusReservedByte] = 0;
    f.data[kStatusActiveLimitsByte] = d.active_limits;
    put(f.data, kStatusMissedCycles, saturated(kStatusMissedCycles, d.missed_cycles, &sat));
    put(f.data, kStatusRejectedFrames, saturated(kStatusRejectedFrames, d.rejected_frames, &sat));
  } else {
    const StatusTiming& t = in.timing;
    put(f.data, kStatusWakeP99, saturated(kStatusWakeP99, t.wake_latency_p99_us, &sat));
    put(f.data, kStatusWakeMax, saturated(kStatusWakeMax, t.wake_latency_max_us, &sat));
    put(f.data, kStatusComputeMax, saturated(kStatusComputeMax, t.compute_max_us, &sat));
  }
  put(f.data, kStatusAlive, in.alive);
  put(f.data, kStatusPage, page);
  seal(&f, kStatusCrcByte);
  return finish(f, sat, out);
}

DecodeResult decode_status(const CanFrame& f, uint8_t node, StatusMsg* out,
                           BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kStatus, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kStatusCrcByte)) return DecodeResult::kBadCrc;
  const uint8_t page = get(f.data, kStatusPage);
  if (page >= kStatusPageCount) return DecodeResult::kBadField;
  StatusMsg m;
  m.page = static_cast<StatusPage>(page);
  m.alive = get(f.data, kStatusAlive);
  if (m.page == StatusPage::kDrive) {
    const uint8_t state = static_cast<uint8_t>(get(f.data, kStatusDriveState));
    const uint8_t fault = static_cast<uint8_t>(get(f.data, kStatusFaultCode));
    const uint8_t limits = f.data[kStatusActiveLimitsByte];
    if (!is_valid_drive_state(state) || !is_valid_fault_code(fault) ||
        f.data[kStatusReservedByte] != 0 || (limits & ~kStatusActiveLimitsMask)) {
      return DecodeResult::kBadField;
    }
    m.drive.state = static_cast<DriveState>(state);
    m.drive.fault = static_cast<FaultCode>(fault);
    m.drive.active_limits = limits;
    m.drive.missed_cycles = static_cast<uint32_t>(get(f.data, kStatusMissedCycles));
    m.drive.rejected_frames = static_cast<uint32_t>(get(f.data, kStatusRejectedFrames));
  } else {
    m.timing.wake_latency_p99_us = static_cast<uint32_t>(get(f.data, kStatusWakeP99));
    m.timing.wake_latency_max_us = static_cast<uint32_t>(get(f.data, kStatusWakeMax));
    m.timing.compute_max_us = static_cast<uint32_t>(get(f.data, kStatusComputeMax));
  }
  *out = m;
  return DecodeResult::kOk;
}

// ---- EMCY --------------------------------------------------------------------

EncodeResult encode_emcy(uint8_t node, const EmcyMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_fault_code(static_cast<uint8_t>(in.fault))) return EncodeResult::kBadField;
  bool sat = false;
  CanFrame f = begin(emcy_id(node), kEmcy, fmt);
  put(f.data, kEmcyErrorCode, in.error_code);
  put(f.data, kEmcyErrorRegister, in.error_register);
  put(f.data, kEmcyFaultCode, static_cast<uint8_t>(in.fault));
  put(f.data, kEmcyCycle, in.cycle);
  put(f.data, kEmcyDetail, saturated(kEmcyDetail, in.detail, &sat));
  return finish(f, sat, out);
}

DecodeResult decode_emcy(const CanFrame& f, uint8_t node, EmcyMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kEmcy, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t fault = static_cast<uint8_t>(get(f.data, kEmcyFaultCode));
  if (!is_valid_fault_code(fault)) return DecodeResult::kBadField;
  out->error_code = static_cast<uint16_t>(get(f.data, kEmcyErrorCode));
  out->error_register = static_cast<uint8_t>(get(f.data, kEmcyErrorRegister));
  out->fault = static_cast<FaultCode>(fault);
  out->cycle = static_cast<uint8_t>(get(f.data, kEmcyCycle));
  out->detail = static_cast<uint32_t>(get(f.data, kEmcyDetail));
  return DecodeResult::kOk;
}

// ---- HEARTBEAT ---------------------------------------------------------------

EncodeResult encode_heartbeat(uint8_t node, const HeartbeatMsg& in, CanFrame* out,
                              BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_nmt_state(static_cast<uint8_t>(in.state))) return EncodeResult::kBadField;
  CanFrame f = begin(heartbeat_id(node), kHeartbeat, fmt);
  put(f.data, kHeartbeatState, static_cast<uint8_t>(in.state));
  return finish(f, false, out);
}

DecodeResult decode_heartbeat(const CanFrame& f, uint8_t node, HeartbeatMsg* out,
                              BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kHeartbeat, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t state = static_cast<uint8_t>(get(f.data, kHeartbeatState));
  if (!is_valid_nmt_state(state)) return DecodeResult::kBadField;
  out->state = static_cast<NmtState>(state);
  return DecodeResult::kOk;
}

// ---- names -------------------------------------------------------------------

}  // namespace mrm
