// SPDX-License-Identifier: Apache-2.0
// The codec's constants of the joint bus: every COB-ID, DLC, byte position,
// LSB and range, taken at compile time from the one table of frames and
// signals (wire_table.h) and the value tables (wire_values.h). The codec, the
// simulator and the tools read these names; the DBC (config/mrm.dbc) and
// PROTOCOL.md's tables are generated from the same table (`mrm-wire-gen`).
//
// 11-bit ids, all multi-byte fields little endian; classic CAN or CAN FD
// with BRS (BusFormat), the same bytes in both.
// See firmware/protocol/PROTOCOL.md for the rationale.
#pragma once

#include <cstdint>

#include "firmware/protocol/enums.h"
#include "firmware/protocol/wire_table.h"
#include "firmware/protocol/wire_values.h"

namespace mrm {
namespace wire {

// ---- Node ids -------------------------------------------------------------
constexpr uint8_t kMinNode = 1;  // joint index 1..63 (CANopen node id range 1..127, we use 6 bits)
constexpr uint8_t kMaxNode = signal("NMT", "Node").max_raw;
constexpr uint8_t kNmtAllNodes = 0;  // NMT node byte 0 addresses every node

// ---- COB-IDs (CANopen pre-defined connection set) --------------------------
constexpr uint32_t kNmtId = message("NMT").base_id;
constexpr uint32_t kSyncId = message("SYNC").base_id;
constexpr uint32_t kEmcyBase = message("EMCY").base_id;        // + node
constexpr uint32_t kSensorBase = message("SENSOR").base_id;    // + node, TPDO1 of the sensor board
constexpr uint32_t kCommandBase = message("COMMAND").base_id;  // + node, RPDO1 of the amplifier
constexpr uint32_t kStatusBase =
    message("STATUS").base_id;  // + node, TPDO2 of the joint controller
constexpr uint32_t kHeartbeatBase = message("HEARTBEAT").base_id;  // + node
constexpr uint32_t kMaxStandardId = 0x7FF;

// ---- DLCs (exact: a decoder rejects any other length) ----------------------
constexpr uint8_t kNmtDlc = message("NMT").dlc;
constexpr uint8_t kSyncDlc = message("SYNC").dlc;
constexpr uint8_t kSensorDlc = message("SENSOR").dlc;
constexpr uint8_t kCommandDlc = message("COMMAND").dlc;
constexpr uint8_t kStatusDlc = message("STATUS").dlc;
constexpr uint8_t kEmcyDlc = message("EMCY").dlc;
constexpr uint8_t kHeartbeatDlc = message("HEARTBEAT").dlc;
// On a CAN FD bus (BusFormat::kFd): FD frames with BRS of these lengths.
constexpr uint8_t kNmtFdDlc = message("NMT").fd_dlc;
constexpr uint8_t kSyncFdDlc = message("SYNC").fd_dlc;
constexpr uint8_t kSensorFdDlc = message("SENSOR").fd_dlc;
constexpr uint8_t kCommandFdDlc = message("COMMAND").fd_dlc;
constexpr uint8_t kStatusFdDlc = message("STATUS").fd_dlc;
constexpr uint8_t kEmcyFdDlc = message("EMCY").fd_dlc;
constexpr uint8_t kHeartbeatFdDlc = message("HEARTBEAT").fd_dlc;

// ---- Cycle times (DBC GenMsgCycleTime) -------------------------------------
constexpr uint16_t kControlCycleMs =
    message("SYNC").cycle_ms;  // SYNC, SENSOR, COMMAND: one each per cycle
constexpr uint16_t kStatusCycleMs =
    message("STATUS").cycle_ms;  // one page per period, pages alternate
constexpr uint16_t kHeartbeatCycleMs = message("HEARTBEAT").cycle_ms;

// ---- E2E (CRC-8H2F + 4-bit alive counter) ----------------------------------
constexpr uint8_t kCrcPoly = 0x2F;  // AUTOSAR E2E Profile 2, CRC-8H2F
constexpr uint8_t kCrcInit = 0xFF;
constexpr uint8_t kCrcXorOut = 0xFF;
constexpr uint8_t kAliveMax = signal("SENSOR", "AliveCounter").max_raw;  // 0..15, wraps to 0

// ---- SYNC -----------------------------------------------------------------
// The full 32-bit cycle index, so that a controller that restarts mid-run
// knows the absolute bench time t = counter * kControlCycleMs from the next
// SYNC. +1 per cycle, wraps 2^32 - 1 -> 0 (49.7 days at 1 kHz). CANopen's SYNC
// has 0 or 1 byte (counter 1..240): a deliberate deviation, see PROTOCOL.md.
// The 8-bit cycle fields of SENSOR, COMMAND and EMCY carry counter & 0xFF.
constexpr uint8_t kSyncCounterByte = byte_of("SYNC", "Counter");  // u32 little endian, bytes 0..3
constexpr uint8_t kSyncCounterBytes = signal("SYNC", "Counter").bits / 8;
constexpr uint32_t kSyncCounterMax = signal("SYNC", "Counter").max_raw;
constexpr uint32_t kCycleByteMask =
    signal("SENSOR", "Cycle").max_raw;  // cycle byte = SYNC counter & kCycleByteMask
static_assert(kSyncCounterByte + kSyncCounterBytes == kSyncDlc, "SYNC is the counter only");

// ---- NMT ------------------------------------------------------------------
constexpr uint8_t kNmtCommandByte = byte_of("NMT", "Command");
constexpr uint8_t kNmtNodeByte = byte_of("NMT", "Node");

// ---- SENSOR 0x180+N (sensor board -> joint controller), DLC 8 --------------
constexpr uint8_t kSensorPositionByte = byte_of("SENSOR", "Position");  // int24, 3 bytes
constexpr uint8_t kSensorPositionBits = signal("SENSOR", "Position").bits;
constexpr double kPositionLsbRad =
    signal("SENSOR", "Position").lsb;  // encoder resolution, rad/count
constexpr int32_t kPositionMaxCounts =
    static_cast<int32_t>(signal("SENSOR", "Position").max_raw);  // 2^23 - 1 -> +-64.592 rad
// -2^23 is reserved (invalid): the range is symmetric so that saturation and
// negation never overflow, and a decoder rejects the reserved value.
constexpr int32_t kPositionMinCounts = -kPositionMaxCounts;
constexpr uint8_t kSensorTorqueByte = byte_of("SENSOR", "JointTorque");  // int16, link side
constexpr double kJointTorqueLsbNm = signal("SENSOR", "JointTorque").lsb;
constexpr int32_t kJointTorqueMaxCounts =
    static_cast<int32_t>(signal("SENSOR", "JointTorque").max_raw);  // -32768 reserved (invalid)
constexpr int32_t kJointTorqueMinCounts = -kJointTorqueMaxCounts;
constexpr uint8_t kSensorCycleByte = byte_of("SENSOR", "Cycle");  // SYNC counter & 0xFF it answers
constexpr uint8_t kSensorAliveByte = signal("SENSOR", "AliveCounter").start_bit / 8;  // + flags
constexpr uint8_t kSensorFlagEncoderFault = mask_of("SENSOR", "EncoderFault");
constexpr uint8_t kSensorFlagTorqueSensorFault = mask_of("SENSOR", "TorqueSensorFault");
constexpr uint8_t kSensorFlagAmpWatchdog = mask_of("SENSOR", "AmpWatchdog");
// The flag byte's bits no signal uses: must be 0.
constexpr uint8_t kSensorFlagReserved =
    static_cast<uint8_t>(~(mask_of("SENSOR", "AliveCounter") | kSensorFlagEncoderFault |
                           kSensorFlagTorqueSensorFault | kSensorFlagAmpWatchdog));
constexpr uint8_t kSensorCrcByte = byte_of("SENSOR", "Crc");

// ---- COMMAND 0x200+N (joint controller -> amplifier), DLC 5 ----------------
constexpr uint8_t kCommandTorqueByte = byte_of("COMMAND", "MotorTorque");  // int16
constexpr double kMotorTorqueLsbNm = signal("COMMAND", "MotorTorque").lsb;
constexpr int32_t kMotorTorqueMaxCounts =
    static_cast<int32_t>(signal("COMMAND", "MotorTorque").max_raw);  // -32768 reserved (invalid)
constexpr int32_t kMotorTorqueMinCounts = -kMotorTorqueMaxCounts;
constexpr uint8_t kCommandCycleByte = byte_of("COMMAND", "Cycle");  // SYNC counter & 0xFF
constexpr uint8_t kCommandAliveByte = signal("COMMAND", "AliveCounter").start_bit / 8;  // + flags
constexpr uint8_t kCommandFlagTorqueEnable = mask_of("COMMAND", "TorqueEnable");        // 0 = off
constexpr uint8_t kCommandFlagReserved =
    static_cast<uint8_t>(~(mask_of("COMMAND", "AliveCounter") | kCommandFlagTorqueEnable));
constexpr uint8_t kCommandCrcByte = byte_of("COMMAND", "Crc");

// ---- STATUS 0x280+N (joint controller -> all), DLC 8, multiplexed ----------
constexpr uint8_t kStatusMuxByte = signal("STATUS", "Page").start_bit / 8;  // alive + page
constexpr uint8_t kStatusMuxShift = signal("STATUS", "Page").start_bit % 8;
constexpr uint8_t kStatusPageCount = signal("STATUS", "Page").max_raw + 1;
constexpr uint8_t kStatusCrcByte = byte_of("STATUS", "Crc");
// page 0: drive
constexpr uint8_t kStatusDriveStateByte = byte_of("STATUS", "DriveState");
constexpr uint8_t kStatusFaultCodeByte = byte_of("STATUS", "FaultCode");  // latched
constexpr uint8_t kStatusReservedByte = kStatusFaultCodeByte + 1;         // must be 0
constexpr uint8_t kStatusActiveLimitsByte = signal("STATUS", "TorqueLimitActive").start_bit / 8;
constexpr uint8_t kStatusActiveLimitsMask = mask_of("STATUS", "TorqueLimitActive") |
                                            mask_of("STATUS", "VelocityLimitActive") |
                                            mask_of("STATUS", "PositionLimitActive");
constexpr uint8_t kStatusMissedCyclesByte = byte_of("STATUS", "MissedCycles");  // saturating
constexpr uint8_t kStatusRejectedFramesByte = byte_of("STATUS", "RejectedFrames");
constexpr uint32_t kStatusCounterMax = signal("STATUS", "MissedCycles").max_raw;
// page 1: timing, all u16 in microseconds, saturating
constexpr uint8_t kStatusWakeP99Byte = byte_of("STATUS", "WakeLatencyP99");
constexpr uint8_t kStatusWakeMaxByte = byte_of("STATUS", "WakeLatencyMax");
constexpr uint8_t kStatusComputeMaxByte = byte_of("STATUS", "ComputeMax");
constexpr uint32_t kStatusTimingMaxUs = signal("STATUS", "ComputeMax").max_raw;

// ---- EMCY 0x080+N, DLC 8 (not CRC protected, like CANopen) -----------------
constexpr uint8_t kEmcyErrorCodeByte = byte_of("EMCY", "ErrorCode");  // u16 CANopen error code
constexpr uint8_t kEmcyErrorRegisterByte = byte_of("EMCY", "ErrorRegister");
constexpr uint8_t kEmcyFaultCodeByte = byte_of("EMCY", "FaultCode");
constexpr uint8_t kEmcyCycleByte = byte_of("EMCY", "Cycle");    // SYNC counter & 0xFF at the fault
constexpr uint8_t kEmcyDetailByte = byte_of("EMCY", "Detail");  // u24 detail (e.g. a count)
constexpr uint32_t kEmcyDetailMax = signal("EMCY", "Detail").max_raw;

// CANopen error register bits (CiA 301 object 0x1001)
#define MRM_WIRE_ERR_REG_BIT(name, bit, ...) constexpr uint8_t name = bit;
MRM_WIRE_ERROR_REGISTER_BITS(MRM_WIRE_ERR_REG_BIT)
#undef MRM_WIRE_ERR_REG_BIT

// ---- HEARTBEAT 0x700+N, DLC 1 ----------------------------------------------
constexpr uint8_t kHeartbeatStateByte = byte_of("HEARTBEAT", "NmtState");

// ---- Facts stated twice that must agree -----------------------------------------
// One alive counter and one cycle byte for every frame that has them (the
// codec and E2E use kAliveMax and kCycleByteMask for all).
static_assert(signal("COMMAND", "AliveCounter").max_raw == kAliveMax &&
                  signal("STATUS", "AliveCounter").max_raw == kAliveMax,
              "every alive counter has SENSOR's range");
static_assert(signal("COMMAND", "Cycle").max_raw == kCycleByteMask &&
                  signal("EMCY", "Cycle").max_raw == kCycleByteMask,
              "every cycle field is the SYNC counter's low byte");
// The STATUS limit bits are the ActiveLimit values (wire_values.h).
static_assert(
    mask_of("STATUS", "TorqueLimitActive") == static_cast<uint8_t>(ActiveLimit::kTorque) &&
        mask_of("STATUS", "VelocityLimitActive") == static_cast<uint8_t>(ActiveLimit::kVelocity) &&
        mask_of("STATUS", "PositionLimitActive") == static_cast<uint8_t>(ActiveLimit::kPosition),
    "STATUS limit bits != MRM_WIRE_ACTIVE_LIMITS");
#define MRM_WIRE_LIMIT_BIT(e, v, ...) | (v)
static_assert(kStatusActiveLimitsMask == (0 MRM_WIRE_ACTIVE_LIMITS(MRM_WIRE_LIMIT_BIT)),
              "an ActiveLimit without its STATUS signal");
#undef MRM_WIRE_LIMIT_BIT
// The enumerations fill the fields that carry them.
static_assert(signal("NMT", "Command").bits == 8 * sizeof(NmtCommand) &&
                  signal("HEARTBEAT", "NmtState").bits == 8 * sizeof(NmtState) &&
                  signal("STATUS", "DriveState").bits == 8 * sizeof(DriveState) &&
                  signal("STATUS", "FaultCode").bits == 8 * sizeof(FaultCode) &&
                  signal("EMCY", "FaultCode").bits == 8 * sizeof(FaultCode) &&
                  signal("EMCY", "ErrorCode").bits == 8 * sizeof(EmcyCode),
              "an enumeration wider or narrower than its field");

}  // namespace wire
}  // namespace mrm
