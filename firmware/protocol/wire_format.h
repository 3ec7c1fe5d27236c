// The wire format of the joint bus: every COB-ID, DLC, bit position, LSB and
// range, defined once. The codec, the simulator, the tools and the DBC
// agreement test (tests/protocol/dbc_agreement_test.cc) all read these; the
// test fails if config/mrm.dbc drifts from them.
//
// Classic CAN, 11-bit ids, all multi-byte fields little endian.
// See firmware/protocol/PROTOCOL.md for the rationale.
#pragma once

#include <cstdint>

namespace mrm {
namespace wire {

// ---- Node ids -------------------------------------------------------------
constexpr uint8_t kMinNode = 1;  // joint index 1..63 (CANopen node id range 1..127, we use 6 bits)
constexpr uint8_t kMaxNode = 63;
constexpr uint8_t kNmtAllNodes = 0;  // NMT node byte 0 addresses every node

// ---- COB-IDs (CANopen pre-defined connection set) --------------------------
constexpr uint32_t kNmtId = 0x000;
constexpr uint32_t kSyncId = 0x080;
constexpr uint32_t kEmcyBase = 0x080;       // + node
constexpr uint32_t kSensorBase = 0x180;     // + node, TPDO1 of the sensor board
constexpr uint32_t kCommandBase = 0x200;    // + node, RPDO1 of the amplifier
constexpr uint32_t kStatusBase = 0x280;     // + node, TPDO2 of the joint controller
constexpr uint32_t kHeartbeatBase = 0x700;  // + node
constexpr uint32_t kMaxStandardId = 0x7FF;

// ---- DLCs (exact: a decoder rejects any other length) ----------------------
constexpr uint8_t kNmtDlc = 2;
constexpr uint8_t kSyncDlc = 4;
constexpr uint8_t kSensorDlc = 8;
constexpr uint8_t kCommandDlc = 5;
constexpr uint8_t kStatusDlc = 8;
constexpr uint8_t kEmcyDlc = 8;
constexpr uint8_t kHeartbeatDlc = 1;

// ---- Cycle times (DBC GenMsgCycleTime) -------------------------------------
constexpr uint16_t kControlCycleMs = 1;   // SYNC, SENSOR, COMMAND: one each per control cycle
constexpr uint16_t kStatusCycleMs = 100;  // one STATUS page per period, pages alternate
constexpr uint16_t kHeartbeatCycleMs = 100;

// ---- E2E (CRC-8H2F + 4-bit alive counter) ----------------------------------
constexpr uint8_t kCrcPoly = 0x2F;  // AUTOSAR E2E Profile 2, CRC-8H2F
constexpr uint8_t kCrcInit = 0xFF;
constexpr uint8_t kCrcXorOut = 0xFF;
constexpr uint8_t kAliveMax = 15;  // counter runs 0..15 and wraps to 0

// ---- SYNC -----------------------------------------------------------------
// The full 32-bit cycle index, so that a controller that restarts mid-run
// knows the absolute bench time t = counter * kControlCycleMs from the next
// SYNC. +1 per cycle, wraps 2^32 - 1 -> 0 (49.7 days at 1 kHz). CANopen's SYNC
// has 0 or 1 byte (counter 1..240): a deliberate deviation, see PROTOCOL.md.
// The 8-bit cycle fields of SENSOR, COMMAND and EMCY carry counter & 0xFF.
constexpr uint8_t kSyncCounterByte = 0;   // u32 little endian, bytes 0..3
constexpr uint8_t kSyncCounterBytes = 4;  // == kSyncDlc
constexpr uint32_t kSyncCounterMax = 0xFFFFFFFF;
constexpr uint32_t kCycleByteMask = 0xFF;  // cycle byte = SYNC counter & kCycleByteMask
static_assert(kSyncCounterByte + kSyncCounterBytes == kSyncDlc, "SYNC is the counter only");

// ---- NMT ------------------------------------------------------------------
constexpr uint8_t kNmtCommandByte = 0;
constexpr uint8_t kNmtNodeByte = 1;

// ---- SENSOR 0x180+N (sensor board -> joint controller), DLC 8 --------------
constexpr uint8_t kSensorPositionByte = 0;  // int24, 3 bytes
constexpr uint8_t kSensorPositionBits = 24;
constexpr double kPositionLsbRad = 7.7e-6;       // encoder resolution, rad per count
constexpr int32_t kPositionMaxCounts = 8388607;  // 2^23 - 1 -> +-64.592 rad
// -2^23 is reserved (invalid): the range is symmetric so that saturation and
// negation never overflow, and a decoder rejects the reserved value.
constexpr int32_t kPositionMinCounts = -kPositionMaxCounts;
constexpr uint8_t kSensorTorqueByte = 3;  // int16, link-side joint torque
constexpr double kJointTorqueLsbNm = 1e-3;
constexpr int32_t kJointTorqueMaxCounts = 32767;  // +-32.767 Nm; -32768 reserved (invalid)
constexpr int32_t kJointTorqueMinCounts = -kJointTorqueMaxCounts;
constexpr uint8_t kSensorCycleByte = 5;                 // SYNC counter & 0xFF it answers
constexpr uint8_t kSensorAliveByte = 6;                 // bits 0-3 alive, bits 4-7 flags
constexpr uint8_t kSensorFlagEncoderFault = 0x10;       // byte 6 bit 4
constexpr uint8_t kSensorFlagTorqueSensorFault = 0x20;  // byte 6 bit 5
constexpr uint8_t kSensorFlagAmpWatchdog = 0x40;        // byte 6 bit 6
constexpr uint8_t kSensorFlagReserved = 0x80;           // must be 0
constexpr uint8_t kSensorCrcByte = 7;

// ---- COMMAND 0x200+N (joint controller -> amplifier), DLC 5 ----------------
constexpr uint8_t kCommandTorqueByte = 0;  // int16 motor torque
constexpr double kMotorTorqueLsbNm = 2e-5;
constexpr int32_t kMotorTorqueMaxCounts = 32767;  // +-0.65534 Nm; -32768 reserved (invalid)
constexpr int32_t kMotorTorqueMinCounts = -kMotorTorqueMaxCounts;
constexpr uint8_t kCommandCycleByte = 2;            // SYNC counter & 0xFF it answers
constexpr uint8_t kCommandAliveByte = 3;            // bits 0-3 alive, bits 4-7 flags
constexpr uint8_t kCommandFlagTorqueEnable = 0x10;  // byte 3 bit 4; 0 = amplifier off
constexpr uint8_t kCommandFlagReserved = 0xE0;      // must be 0
constexpr uint8_t kCommandCrcByte = 4;

// ---- STATUS 0x280+N (joint controller -> all), DLC 8, multiplexed ----------
constexpr uint8_t kStatusMuxByte = 6;  // bits 0-3 alive, bits 4-7 page (multiplexer)
constexpr uint8_t kStatusMuxShift = 4;
constexpr uint8_t kStatusPageCount = 2;
constexpr uint8_t kStatusCrcByte = 7;
// page 0: drive
constexpr uint8_t kStatusDriveStateByte = 0;    // u8 DriveState
constexpr uint8_t kStatusFaultCodeByte = 1;     // u8 FaultCode (latched)
constexpr uint8_t kStatusReservedByte = 2;      // must be 0
constexpr uint8_t kStatusActiveLimitsByte = 3;  // ActiveLimit bits
constexpr uint8_t kStatusActiveLimitsMask = 0x07;
constexpr uint8_t kStatusMissedCyclesByte = 4;    // u8, saturating
constexpr uint8_t kStatusRejectedFramesByte = 5;  // u8, saturating
constexpr uint32_t kStatusCounterMax = 255;
// page 1: timing, all u16 in microseconds, saturating
constexpr uint8_t kStatusWakeP99Byte = 0;
constexpr uint8_t kStatusWakeMaxByte = 2;
constexpr uint8_t kStatusComputeMaxByte = 4;
constexpr uint32_t kStatusTimingMaxUs = 65535;

// ---- EMCY 0x080+N, DLC 8 (not CRC protected, like CANopen) -----------------
constexpr uint8_t kEmcyErrorCodeByte = 0;  // u16 CANopen error code
constexpr uint8_t kEmcyErrorRegisterByte = 2;
constexpr uint8_t kEmcyFaultCodeByte = 3;  // u8 FaultCode
constexpr uint8_t kEmcyCycleByte = 4;      // SYNC counter & 0xFF at the fault
constexpr uint8_t kEmcyDetailByte = 5;     // u24 detail (e.g. a count)
constexpr uint32_t kEmcyDetailMax = 0xFFFFFF;

// CANopen error register bits (CiA 301 object 0x1001)
constexpr uint8_t kErrRegGeneric = 0x01;
constexpr uint8_t kErrRegCurrent = 0x02;
constexpr uint8_t kErrRegVoltage = 0x04;
constexpr uint8_t kErrRegTemperature = 0x08;
constexpr uint8_t kErrRegCommunication = 0x10;
constexpr uint8_t kErrRegDeviceProfile = 0x20;
constexpr uint8_t kErrRegManufacturer = 0x80;

// ---- HEARTBEAT 0x700+N, DLC 1 ----------------------------------------------
constexpr uint8_t kHeartbeatStateByte = 0;  // u8 NmtState

}  // namespace wire
}  // namespace mrm
