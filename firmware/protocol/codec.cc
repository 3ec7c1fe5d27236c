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

// ---- little-endian byte access ---------------------------------------------
void put_u16(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFF);
  p[1] = static_cast<uint8_t>((v >> 8) & 0xFF);
}
void put_u24(uint8_t* p, uint32_t v) {
  put_u16(p, v);
  p[2] = static_cast<uint8_t>((v >> 16) & 0xFF);
}
void put_u32(uint8_t* p, uint32_t v) {
  put_u24(p, v);
  p[3] = static_cast<uint8_t>((v >> 24) & 0xFF);
}
uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u24(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16);
}
uint32_t get_u32(const uint8_t* p) { return get_u24(p) | (static_cast<uint32_t>(p[3]) << 24); }
// Two's complement via unsigned arithmetic: no implementation-defined shifts.
void put_i16(uint8_t* p, int32_t v) { put_u16(p, static_cast<uint32_t>(v) & 0xFFFF); }
void put_i24(uint8_t* p, int32_t v) { put_u24(p, static_cast<uint32_t>(v) & 0xFFFFFF); }
int32_t get_i16(const uint8_t* p) {
  const int32_t u = get_u16(p);
  return (u & 0x8000) ? u - 0x10000 : u;
}
int32_t get_i24(const uint8_t* p) {
  const int32_t u = static_cast<int32_t>(get_u24(p));
  return (u & 0x800000) ? u - 0x1000000 : u;
}

uint8_t sat_u8(uint32_t v, bool* sat) {
  if (v > 0xFF) {
    *sat = true;
    return 0xFF;
  }
  return static_cast<uint8_t>(v);
}
uint16_t sat_u16(uint32_t v, bool* sat) {
  if (v > 0xFFFF) {
    *sat = true;
    return 0xFFFF;
  }
  return static_cast<uint16_t>(v);
}

// Starts a data frame of message `m` in the bus's format.
CanFrame begin(uint32_t id, const Message& m, BusFormat fmt) {
  CanFrame f;
  f.id = id;
  f.len = dlc_for(m, fmt);
  f.flags = flags_for(fmt);
  return f;
}

void seal(CanFrame* f, uint8_t crc_byte) { f->data[crc_byte] = e2e_crc(f->id, f->data, crc_byte); }

EncodeResult finish(const CanFrame& f, bool saturated, CanFrame* out) {
  *out = f;
  return saturated ? EncodeResult::kSaturated : EncodeResult::kOk;
}

// Format, id, node and length, for a per-node message with COB-ID base + node.
DecodeResult check_node_frame(const CanFrame& f, const Message& m, uint8_t node, BusFormat fmt) {
  const uint32_t base = m.base_id;
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id <= base || f.id > base + kMaxNode) return DecodeResult::kWrongId;
  if (!is_valid_node(node) || f.id != base + node) return DecodeResult::kWrongNode;
  if (f.len != dlc_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

DecodeResult check_fixed_frame(const CanFrame& f, const Message& m, BusFormat fmt) {
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id != m.base_id) return DecodeResult::kWrongId;
  if (f.len != dlc_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

// The table's rows, looked up once at compile time.
constexpr const Message& kNmt = message("NMT");
constexpr const Message& kSync = message("SYNC");
constexpr const Message& kSensor = message("SENSOR");
constexpr const Message& kCommand = message("COMMAND");
constexpr const Message& kStatus = message("STATUS");
constexpr const Message& kEmcy = message("EMCY");
constexpr const Message& kHeartbeat = message("HEARTBEAT");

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
  f.data[kNmtCommandByte] = static_cast<uint8_t>(in.command);
  f.data[kNmtNodeByte] = in.node;
  return finish(f, false, out);
}

DecodeResult decode_nmt(const CanFrame& f, NmtMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_fixed_frame(f, kNmt, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t cmd = f.data[kNmtCommandByte];
  const uint8_t node = f.data[kNmtNodeByte];
  if (!is_valid_nmt_command(cmd) || node > kMaxNode) return DecodeResult::kBadField;
  out->command = static_cast<NmtCommand>(cmd);
  out->node = node;
  return DecodeResult::kOk;
}

// ---- SYNC --------------------------------------------------------------------

EncodeResult encode_sync(const SyncMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  CanFrame f = begin(kSyncId, kSync, fmt);
  put_u32(&f.data[kSyncCounterByte], in.counter);
  return finish(f, false, out);
}

DecodeResult decode_sync(const CanFrame& f, SyncMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_fixed_frame(f, kSync, fmt);
  if (r != DecodeResult::kOk) return r;
  out->counter = get_u32(&f.data[kSyncCounterByte]);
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
  put_i24(&f.data[kSensorPositionByte], pos.counts);
  put_i16(&f.data[kSensorTorqueByte], tau.counts);
  f.data[kSensorCycleByte] = in.cycle;
  uint8_t b = in.alive;
  if (in.encoder_fault) b |= kSensorFlagEncoderFault;
  if (in.torque_sensor_fault) b |= kSensorFlagTorqueSensorFault;
  if (in.amp_watchdog) b |= kSensorFlagAmpWatchdog;
  f.data[kSensorAliveByte] = b;
  seal(&f, kSensorCrcByte);
  return finish(f, pos.status == QuantStatus::kSaturated || tau.status == QuantStatus::kSaturated,
                out);
}

DecodeResult decode_sensor(const CanFrame& f, uint8_t node, SensorMsg* out,
                           BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kSensor, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kSensorCrcByte)) return DecodeResult::kBadCrc;
  const int32_t pos = get_i24(&f.data[kSensorPositionByte]);
  const int32_t tau = get_i16(&f.data[kSensorTorqueByte]);
  const uint8_t b = f.data[kSensorAliveByte];
  if (pos < kPositionMinCounts || tau < kJointTorqueMinCounts || (b & kSensorFlagReserved)) {
    return DecodeResult::kBadField;
  }
  out->position_rad = counts_to_position(pos);
  out->joint_torque_nm = counts_to_joint_torque(tau);
  out->cycle = f.data[kSensorCycleByte];
  out->alive = b & 0x0F;
  out->encoder_fault = (b & kSensorFlagEncoderFault) != 0;
  out->torque_sensor_fault = (b & kSensorFlagTorqueSensorFault) != 0;
  out->amp_watchdog = (b & kSensorFlagAmpWatchdog) != 0;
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
  put_i16(&f.data[kCommandTorqueByte], tau.counts);
  f.data[kCommandCycleByte] = in.cycle;
  f.data[kCommandAliveByte] =
      static_cast<uint8_t>(in.alive | (in.torque_enable ? kCommandFlagTorqueEnable : 0));
  seal(&f, kCommandCrcByte);
  return finish(f, tau.status == QuantStatus::kSaturated, out);
}

DecodeResult decode_command(const CanFrame& f, uint8_t node, CommandMsg* out,
                            BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kCommand, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kCommandCrcByte)) return DecodeResult::kBadCrc;
  const int32_t tau = get_i16(&f.data[kCommandTorqueByte]);
  const uint8_t b = f.data[kCommandAliveByte];
  if (tau < kMotorTorqueMinCounts || (b & kCommandFlagReserved)) return DecodeResult::kBadField;
  out->motor_torque_nm = counts_to_motor_torque(tau);
  out->cycle = f.data[kCommandCycleByte];
  out->alive = b & 0x0F;
  out->torque_enable = (b & kCommandFlagTorqueEnable) != 0;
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
    f.data[kStatusDriveStateByte] = static_cast<uint8_t>(d.state);
    f.data[kStatusFaultCodeByte] = static_cast<uint8_t>(d.fault);
    f.data[kStatusReservedByte] = 0;
    f.data[kStatusActiveLimitsByte] = d.active_limits;
    f.data[kStatusMissedCyclesByte] = sat_u8(d.missed_cycles, &sat);
    f.data[kStatusRejectedFramesByte] = sat_u8(d.rejected_frames, &sat);
  } else {
    const StatusTiming& t = in.timing;
    put_u16(&f.data[kStatusWakeP99Byte], sat_u16(t.wake_latency_p99_us, &sat));
    put_u16(&f.data[kStatusWakeMaxByte], sat_u16(t.wake_latency_max_us, &sat));
    put_u16(&f.data[kStatusComputeMaxByte], sat_u16(t.compute_max_us, &sat));
  }
  f.data[kStatusMuxByte] = static_cast<uint8_t>(in.alive | (page << kStatusMuxShift));
  seal(&f, kStatusCrcByte);
  return finish(f, sat, out);
}

DecodeResult decode_status(const CanFrame& f, uint8_t node, StatusMsg* out,
                           BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kStatus, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kStatusCrcByte)) return DecodeResult::kBadCrc;
  const uint8_t page = static_cast<uint8_t>(f.data[kStatusMuxByte] >> kStatusMuxShift);
  if (page >= kStatusPageCount) return DecodeResult::kBadField;
  StatusMsg m;
  m.page = static_cast<StatusPage>(page);
  m.alive = f.data[kStatusMuxByte] & 0x0F;
  if (m.page == StatusPage::kDrive) {
    const uint8_t state = f.data[kStatusDriveStateByte];
    const uint8_t fault = f.data[kStatusFaultCodeByte];
    const uint8_t limits = f.data[kStatusActiveLimitsByte];
    if (!is_valid_drive_state(state) || !is_valid_fault_code(fault) ||
        f.data[kStatusReservedByte] != 0 || (limits & ~kStatusActiveLimitsMask)) {
      return DecodeResult::kBadField;
    }
    m.drive.state = static_cast<DriveState>(state);
    m.drive.fault = static_cast<FaultCode>(fault);
    m.drive.active_limits = limits;
    m.drive.missed_cycles = f.data[kStatusMissedCyclesByte];
    m.drive.rejected_frames = f.data[kStatusRejectedFramesByte];
  } else {
    m.timing.wake_latency_p99_us = get_u16(&f.data[kStatusWakeP99Byte]);
    m.timing.wake_latency_max_us = get_u16(&f.data[kStatusWakeMaxByte]);
    m.timing.compute_max_us = get_u16(&f.data[kStatusComputeMaxByte]);
  }
  *out = m;
  return DecodeResult::kOk;
}

// ---- EMCY --------------------------------------------------------------------

EncodeResult encode_emcy(uint8_t node, const EmcyMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_fault_code(static_cast<uint8_t>(in.fault))) return EncodeResult::kBadField;
  bool sat = false;
  uint32_t detail = in.detail;
  if (detail > kEmcyDetailMax) {
    detail = kEmcyDetailMax;
    sat = true;
  }
  CanFrame f = begin(emcy_id(node), kEmcy, fmt);
  put_u16(&f.data[kEmcyErrorCodeByte], in.error_code);
  f.data[kEmcyErrorRegisterByte] = in.error_register;
  f.data[kEmcyFaultCodeByte] = static_cast<uint8_t>(in.fault);
  f.data[kEmcyCycleByte] = in.cycle;
  put_u24(&f.data[kEmcyDetailByte], detail);
  return finish(f, sat, out);
}

DecodeResult decode_emcy(const CanFrame& f, uint8_t node, EmcyMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kEmcy, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t fault = f.data[kEmcyFaultCodeByte];
  if (!is_valid_fault_code(fault)) return DecodeResult::kBadField;
  out->error_code = get_u16(&f.data[kEmcyErrorCodeByte]);
  out->error_register = f.data[kEmcyErrorRegisterByte];
  out->fault = static_cast<FaultCode>(fault);
  out->cycle = f.data[kEmcyCycleByte];
  out->detail = get_u24(&f.data[kEmcyDetailByte]);
  return DecodeResult::kOk;
}

// ---- HEARTBEAT ---------------------------------------------------------------

EncodeResult encode_heartbeat(uint8_t node, const HeartbeatMsg& in, CanFrame* out,
                              BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (!is_valid_nmt_state(static_cast<uint8_t>(in.state))) return EncodeResult::kBadField;
  CanFrame f = begin(heartbeat_id(node), kHeartbeat, fmt);
  f.data[kHeartbeatStateByte] = static_cast<uint8_t>(in.state);
  return finish(f, false, out);
}

DecodeResult decode_heartbeat(const CanFrame& f, uint8_t node, HeartbeatMsg* out,
                              BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kHeartbeat, node, fmt);
  if (r != DecodeResult::kOk) return r;
  const uint8_t state = f.data[kHeartbeatStateByte];
  if (!is_valid_nmt_state(state)) return DecodeResult::kBadField;
  out->state = static_cast<NmtState>(state);
  return DecodeResult::kOk;
}

// ---- names -------------------------------------------------------------------

const char* to_string(EncodeResult r) noexcept {
  switch (r) {
    case EncodeResult::kOk:
      return "ok";
    case EncodeResult::kSaturated:
      return "saturated";
    case EncodeResult::kNotFinite:
      return "not_finite";
    case EncodeResult::kBadNode:
      return "bad_node";
    case EncodeResult::kBadField:
      return "bad_field";
  }
  return "unknown";
}

const char* to_string(DecodeResult r) noexcept {
  switch (r) {
    case DecodeResult::kOk:
      return "ok";
    case DecodeResult::kWrongFormat:
      return "wrong_format";
    case DecodeResult::kWrongId:
      return "wrong_id";
    case DecodeResult::kWrongNode:
      return "wrong_node";
    case DecodeResult::kWrongLength:
      return "wrong_length";
    case DecodeResult::kBadCrc:
      return "bad_crc";
    case DecodeResult::kBadField:
      return "bad_field";
  }
  return "unknown";
}

const char* to_string(MessageType t) noexcept {
  switch (t) {
    case MessageType::kUnknown:
      return "unknown";
    case MessageType::kNmt:
      return "nmt";
    case MessageType::kSync:
      return "sync";
    case MessageType::kEmcy:
      return "emcy";
    case MessageType::kSensor:
      return "sensor";
    case MessageType::kCommand:
      return "command";
    case MessageType::kStatus:
      return "status";
    case MessageType::kHeartbeat:
      return "heartbeat";
  }
  return "unknown";
}

}  // namespace mrm
