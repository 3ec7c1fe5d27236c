// SPDX-License-Identifier: Apache-2.0
// The codec's internals, shared by its translation units: where the wire
// table puts each field, the frames' shapes and the checks every decoder
// makes. Not an interface: include only from firmware/protocol/codec*.cc.
#pragma once

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/quantize.h"
#include "firmware/protocol/wire_format.h"

namespace mrm::codec_detail {

using namespace wire;  // NOLINT: this file is the one place the layout is applied

constexpr uint8_t kFdFlags = CanFrame::kFlagFd | CanFrame::kFlagBrs;
constexpr uint8_t kFormatFlags =
    CanFrame::kFlagExtended | kFdFlags | CanFrame::kFlagRemote | CanFrame::kFlagError;

// The flags a data frame of this protocol carries on a bus of this format.
constexpr uint8_t flags_for(BusFormat fmt) { return fmt == BusFormat::kFd ? kFdFlags : 0; }

// ---- the fields, where the wire table puts them ------------------------------
// Little endian, as wide as the table says; signed fields in two's complement
// via unsigned arithmetic (no implementation-defined shifts).
inline void put(uint8_t* d, ByteField f, int64_t raw) {
  const uint64_t u = static_cast<uint64_t>(raw);
  for (uint8_t i = 0; i < f.bytes; ++i) d[f.byte + i] = static_cast<uint8_t>(u >> (8 * i));
}
inline int64_t get(const uint8_t* d, ByteField f) {
  uint64_t u = 0;
  for (uint8_t i = 0; i < f.bytes; ++i) u |= static_cast<uint64_t>(d[f.byte + i]) << (8 * i);
  const uint64_t sign = uint64_t{1} << (8 * f.bytes - 1);
  return f.is_signed && (u & sign) ? static_cast<int64_t>(u) - static_cast<int64_t>(2 * sign)
                                   : static_cast<int64_t>(u);
}
inline void put(uint8_t* d, BitField f, uint32_t raw) {
  d[f.byte] = static_cast<uint8_t>((d[f.byte] & ~f.mask) | ((raw << f.shift) & f.mask));
}
inline uint8_t get(const uint8_t* d, BitField f) {
  return static_cast<uint8_t>((d[f.byte] & f.mask) >> f.shift);
}

// A count as the field carries it: at most its largest raw value (*sat set).
inline uint32_t saturated(ByteField f, uint32_t v, bool* sat) {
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
constexpr ByteField kMotorPosition = byte_field("MOTOR", "MotorPosition");
constexpr ByteField kMotorCycle = byte_field("MOTOR", "Cycle");
constexpr BitField kMotorAlive = bit_field("MOTOR", "AliveCounter");
constexpr uint8_t kMotorCrcByte = byte_of("MOTOR", "Crc");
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
constexpr BitField kContactClass = bit_field("CONTACT", "Class");
constexpr BitField kContactActive = bit_field("CONTACT", "Active");
constexpr ByteField kContactEpisode = byte_field("CONTACT", "Episode");
constexpr ByteField kContactPeak = byte_field("CONTACT", "PeakTorque");
constexpr ByteField kContactDuration = byte_field("CONTACT", "Duration");
constexpr BitField kContactAlive = bit_field("CONTACT", "AliveCounter");
constexpr BitField kContactPulses = bit_field("CONTACT", "Pulses");
constexpr uint8_t kContactCrcByte = byte_of("CONTACT", "Crc");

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
constexpr Shape kMotor = shape_of("MOTOR");
constexpr Shape kStatus = shape_of("STATUS");
constexpr Shape kEmcy = shape_of("EMCY");
constexpr Shape kHeartbeat = shape_of("HEARTBEAT");
constexpr Shape kContact = shape_of("CONTACT");
constexpr uint8_t len_for(Shape m, BusFormat fmt) {
  return fmt == BusFormat::kFd ? m.fd_dlc : m.dlc;
}

// Starts a data frame of message `m` in the bus's format.
inline CanFrame begin(uint32_t id, Shape m, BusFormat fmt) {
  CanFrame f;
  f.id = id;
  f.len = len_for(m, fmt);
  f.flags = flags_for(fmt);
  return f;
}

inline void seal(CanFrame* f, uint8_t crc_byte) {
  f->data[crc_byte] = e2e_crc(f->id, f->data, crc_byte);
}

inline EncodeResult finish(const CanFrame& f, bool saturated, CanFrame* out) {
  *out = f;
  return saturated ? EncodeResult::kSaturated : EncodeResult::kOk;
}

// Format, id, node and length, for a per-node message with COB-ID base + node.
inline DecodeResult check_node_frame(const CanFrame& f, Shape m, uint8_t node, BusFormat fmt) {
  const uint32_t base = m.base_id;
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id <= base || f.id > base + kMaxNode) return DecodeResult::kWrongId;
  if (!is_valid_node(node) || f.id != base + node) return DecodeResult::kWrongNode;
  if (f.len != len_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

inline DecodeResult check_fixed_frame(const CanFrame& f, Shape m, BusFormat fmt) {
  if ((f.flags & kFormatFlags) != flags_for(fmt)) return DecodeResult::kWrongFormat;
  if (f.id != m.base_id) return DecodeResult::kWrongId;
  if (f.len != len_for(m, fmt)) return DecodeResult::kWrongLength;
  return DecodeResult::kOk;
}

inline bool crc_ok(const CanFrame& f, uint8_t crc_byte) {
  return f.data[crc_byte] == e2e_crc(f.id, f.data, crc_byte);
}

// check_node_frame, then the CRC in crc_byte.
inline DecodeResult check_sealed_node_frame(const CanFrame& f, Shape m, uint8_t node, BusFormat fmt,
                                            uint8_t crc_byte) {
  const DecodeResult r = check_node_frame(f, m, node, fmt);
  if (r != DecodeResult::kOk) return r;
  return crc_ok(f, crc_byte) ? DecodeResult::kOk : DecodeResult::kBadCrc;
}

}  // namespace mrm::codec_detail
