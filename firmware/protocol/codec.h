// SPDX-License-Identifier: Apache-2.0
// Encode/decode of every frame on the joint bus. Layout: wire_format.h;
// description: PROTOCOL.md; machine-readable: config/mrm.dbc.
//
// HARD-REAL-TIME: every function is noexcept, allocation-free and O(1).
//
// Encoding takes physical values. Out-of-range values saturate and the result
// is kSaturated (the frame is written and valid). NaN/inf (kNotFinite) and any
// invalid field (kBadNode, kBadField) leave *out untouched: the frame is built
// in a local and copied only on success, so nothing half-built can be sent.
//
// Decoding checks, in this order: frame format (data, 11-bit, and the bus's
// format: classic, or FD with BRS), id, node, exact DLC (of that format), CRC,
// then field ranges; it reads no byte at or beyond len and writes *out only on
// kOk. Every encoder and decoder takes the bus format (default classic): on
// FD the frame carries kFlagFd | kFlagBrs and the table's fd_dlc; the bytes,
// the CRC and every check are the same.
#pragma once

#include "firmware/util/named_enum.h"

#include <cstdint>

#include "firmware/ports/can_frame.h"
#include "firmware/protocol/enums.h"
#include "firmware/protocol/wire_format.h"

namespace mrm {

// kSaturated: written, at least one value clipped to its range. Not written:
// kNotFinite (NaN or inf), kBadNode (outside 1..63), kBadField (an enum,
// counter or flag out of range).
// clang-format off
#define MRM_ENCODE_RESULTS(C) \
  C(kOk, "ok")                \
  C(kSaturated, "saturated")  \
  C(kNotFinite, "not_finite") \
  C(kBadNode, "bad_node")     \
  C(kBadField, "bad_field")
// clang-format on
MRM_NAMED_ENUM(EncodeResult, MRM_ENCODE_RESULTS)

// True when *out holds a frame that may be sent.
constexpr bool written(EncodeResult r) noexcept {
  return r == EncodeResult::kOk || r == EncodeResult::kSaturated;
}

// kWrongFormat: extended id, remote, error frame, or not the bus's format
// (FD+BRS / classic); kWrongId: not this message type; kWrongNode: this type,
// another node (or the expected node invalid); kWrongLength: DLC differs from
// the protocol's; kBadField: enum out of range, reserved bits or raw value.
// clang-format off
#define MRM_DECODE_RESULTS(C)     \
  C(kOk, "ok")                    \
  C(kWrongFormat, "wrong_format") \
  C(kWrongId, "wrong_id")         \
  C(kWrongNode, "wrong_node")     \
  C(kWrongLength, "wrong_length") \
  C(kBadCrc, "bad_crc")           \
  C(kBadField, "bad_field")
// clang-format on
MRM_NAMED_ENUM(DecodeResult, MRM_DECODE_RESULTS)

// HARD-REAL-TIME. A receiver's (the joint's, the simulated board's) count of one
// frame the decoder refused (r != kOk), by its reason: CRC, length, else a field.
inline void count_refused(DecodeResult r, uint64_t* bad_crc, uint64_t* bad_length,
                          uint64_t* bad_field) noexcept {
  ++*(r == DecodeResult::kBadCrc        ? bad_crc
      : r == DecodeResult::kWrongLength ? bad_length
                                        : bad_field);
}

// ---- Messages (physical units in the names) --------------------------------

struct NmtMsg {
  NmtCommand command = NmtCommand::kStart;
  uint8_t node = 0;  // 0 = all
};

// SYNC carries the full 32-bit cycle index (wraps 2^32 - 1 -> 0); every value
// is valid. The u8 `cycle` fields below are its low byte: counter & 0xFF.
struct SyncMsg {
  uint32_t counter = 0;
};

// The cycle byte of SENSOR, COMMAND and EMCY for a SYNC counter.
constexpr uint8_t cycle_byte(uint32_t sync_counter) noexcept {
  return static_cast<uint8_t>(sync_counter & wire::kCycleByteMask);
}

struct SensorMsg {
  double position_rad = 0.0;
  double joint_torque_nm = 0.0;  // link side
  uint8_t cycle = 0;             // SYNC counter & 0xFF this sample answers
  uint8_t alive = 0;             // 0..15
  bool encoder_fault = false;
  bool torque_sensor_fault = false;
  bool amp_watchdog = false;  // amplifier watchdog tripped
};

// The motor encoder of a module that has one (position_sensors motor, both).
struct MotorMsg {
  double theta_rad = 0.0;  // motor angle / gear ratio (link-equivalent)
  uint8_t cycle = 0;       // SYNC counter & 0xFF this sample answers
  uint8_t alive = 0;       // 0..15
};

struct CommandMsg {
  double motor_torque_nm = 0.0;
  uint8_t cycle = 0;  // SYNC counter & 0xFF it answers
  uint8_t alive = 0;  // 0..15
  bool torque_enable = false;
};

struct StatusDrive {
  DriveState state = DriveState::kNotReady;
  FaultCode fault = FaultCode::kNone;
  uint8_t active_limits = 0;     // ActiveLimit bits
  uint32_t missed_cycles = 0;    // saturates at 255 on the wire
  uint32_t rejected_frames = 0;  // saturates at 255 on the wire
};

struct StatusTiming {  // microseconds, saturate at 65535 on the wire
  uint32_t wake_latency_p99_us = 0;
  uint32_t wake_latency_max_us = 0;
  uint32_t compute_max_us = 0;
};

// One STATUS frame carries one page; decode fills the page's struct and zeroes
// the other.
struct StatusMsg {
  StatusPage page = StatusPage::kDrive;
  uint8_t alive = 0;
  StatusDrive drive;
  StatusTiming timing;
};

struct EmcyMsg {
  uint16_t error_code = 0;  // CANopen, see EmcyCode / emcy_code_for()
  uint8_t error_register = 0;
  FaultCode fault = FaultCode::kNone;
  uint8_t cycle = 0;    // SYNC counter & 0xFF at the fault
  uint32_t detail = 0;  // u24, saturates
};

// One contact episode as the joint's monitor reports it (CONTACT).
struct ContactMsg {
  uint8_t klass = 0;  // 0 none, 1 tap, 2 handshake, 3 beating
  bool active = false;
  uint8_t episode = 0;           // counter, wraps
  double peak_torque_nm = 0;     // link side, signed; saturates at +-327.67
  uint32_t duration_cycles = 0;  // saturates at 65535 on the wire
  uint8_t pulses = 0;            // saturates at 15 on the wire
  uint8_t alive = 0;             // 0..15
};

struct HeartbeatMsg {
  NmtState state = NmtState::kBootUp;
};

// ---- Ids --------------------------------------------------------------------

// clang-format off
#define MRM_MESSAGE_TYPES(C) \
  C(kUnknown, "unknown")     \
  C(kNmt, "nmt")             \
  C(kSync, "sync")           \
  C(kEmcy, "emcy")           \
  C(kSensor, "sensor")       \
  C(kCommand, "command")     \
  C(kStatus, "status")       \
  C(kHeartbeat, "heartbeat") \
  C(kMotor, "motor")         \
  C(kContact, "contact")
// clang-format on
MRM_NAMED_ENUM(MessageType, MRM_MESSAGE_TYPES)

struct FrameKind {
  MessageType type = MessageType::kUnknown;
  uint8_t node = 0;  // 0 for NMT and SYNC
};

// Which message an 11-bit id is (by id only; no other check).
FrameKind classify(uint32_t can_id) noexcept;

constexpr bool is_valid_node(uint8_t node) noexcept { return node >= 1 && node <= 63; }
uint32_t sensor_id(uint8_t node) noexcept;
uint32_t command_id(uint8_t node) noexcept;
uint32_t status_id(uint8_t node) noexcept;
uint32_t emcy_id(uint8_t node) noexcept;
uint32_t heartbeat_id(uint8_t node) noexcept;
uint32_t motor_id(uint8_t node) noexcept;
uint32_t contact_id(uint8_t node) noexcept;

// ---- Encode / decode ---------------------------------------------------------

using wire::BusFormat;
constexpr BusFormat kClassic = BusFormat::kClassic;

// The format a received frame is in (FD when it carries kFlagFd): what a
// tool that reads any trace decodes it as.
constexpr BusFormat format_of(const CanFrame& f) noexcept {
  return (f.flags & CanFrame::kFlagFd) ? BusFormat::kFd : BusFormat::kClassic;
}

// A data frame with an 11-bit id in the bus's format (classic; or FD with
// BRS): what a receiver of this protocol looks at. Anything else (error,
// remote, 29-bit, the other format) it counts and drops.
bool is_bus_frame(const CanFrame& f, BusFormat fmt) noexcept;

EncodeResult encode_nmt(const NmtMsg& in, CanFrame* out, BusFormat fmt = kClassic) noexcept;
EncodeResult encode_sync(const SyncMsg& in, CanFrame* out, BusFormat fmt = kClassic) noexcept;
EncodeResult encode_sensor(uint8_t node, const SensorMsg& in, CanFrame* out,
                           BusFormat fmt = kClassic) noexcept;
EncodeResult encode_command(uint8_t node, const CommandMsg& in, CanFrame* out,
                            BusFormat fmt = kClassic) noexcept;
EncodeResult encode_motor(uint8_t node, const MotorMsg& in, CanFrame* out,
                          BusFormat fmt = kClassic) noexcept;
EncodeResult encode_status(uint8_t node, const StatusMsg& in, CanFrame* out,
                           BusFormat fmt = kClassic) noexcept;
EncodeResult encode_emcy(uint8_t node, const EmcyMsg& in, CanFrame* out,
                         BusFormat fmt = kClassic) noexcept;
EncodeResult encode_contact(uint8_t node, const ContactMsg& in, CanFrame* out,
                            BusFormat fmt = kClassic) noexcept;
EncodeResult encode_heartbeat(uint8_t node, const HeartbeatMsg& in, CanFrame* out,
                              BusFormat fmt = kClassic) noexcept;

DecodeResult decode_nmt(const CanFrame& f, NmtMsg* out, BusFormat fmt = kClassic) noexcept;
DecodeResult decode_sync(const CanFrame& f, SyncMsg* out, BusFormat fmt = kClassic) noexcept;
DecodeResult decode_sensor(const CanFrame& f, uint8_t node, SensorMsg* out,
                           BusFormat fmt = kClassic) noexcept;
DecodeResult decode_command(const CanFrame& f, uint8_t node, CommandMsg* out,
                            BusFormat fmt = kClassic) noexcept;
DecodeResult decode_motor(const CanFrame& f, uint8_t node, MotorMsg* out,
                          BusFormat fmt = kClassic) noexcept;
DecodeResult decode_status(const CanFrame& f, uint8_t node, StatusMsg* out,
                           BusFormat fmt = kClassic) noexcept;
DecodeResult decode_emcy(const CanFrame& f, uint8_t node, EmcyMsg* out,
                         BusFormat fmt = kClassic) noexcept;
DecodeResult decode_contact(const CanFrame& f, uint8_t node, ContactMsg* out,
                            BusFormat fmt = kClassic) noexcept;
DecodeResult decode_heartbeat(const CanFrame& f, uint8_t node, HeartbeatMsg* out,
                              BusFormat fmt = kClassic) noexcept;

// True if an NMT message addresses this node (its own id or 0 = all).
constexpr bool nmt_addresses(const NmtMsg& m, uint8_t node) noexcept {
  return m.node == 0 || m.node == node;
}

}  // namespace mrm
