// Enumerations carried on the wire, with names for tools and logs.
// The to_string names are the VAL_ descriptions in config/mrm.dbc (the DBC
// agreement test compares them), so keep them stable: snake_case, no spaces.
#pragma once

#include <cstdint>

namespace mrm {

// NMT command byte (CiA 301).
enum class NmtCommand : uint8_t {
  kStart = 1,  // -> operational
  kStop = 2,   // -> stopped
  kEnterPreOperational = 128,
  kResetNode = 129,  // also clears a latched fault
  kResetCommunication = 130,
};

// NMT state as sent in the heartbeat (CiA 301).
enum class NmtState : uint8_t {
  kBootUp = 0,
  kStopped = 4,
  kOperational = 5,
  kPreOperational = 127,
};

// CiA 402-like drive state. "Switched On" and "Quick Stop Active" are not used:
// the joint goes from ready (pre-operational) straight to operation enabled.
enum class DriveState : uint8_t {
  kNotReady = 0,
  kSwitchOnDisabled = 1,
  kReadyToSwitchOn = 2,  // NMT pre-operational, amplifier off
  kOperationEnabled = 3,
  kFaultReaction = 4,
  kFault = 5,
};
constexpr uint8_t kDriveStateMax = 5;

// Project fault codes (STATUS page 0 byte 1, EMCY byte 3). Numbers are wire
// values: append, never renumber.
enum class FaultCode : uint8_t {
  kNone = 0,
  kSensorTimeout = 1,  // no valid sensor frame within the deadline
  kSensorInvalid = 2,  // CRC / alive counter / range failures for N cycles
  kNonFinite = 3,      // NaN or inf in the control law
  kPositionLimit = 4,
  kVelocityLimit = 5,
  kSyncLost = 6,
  kBusOff = 7,
  kTimingOverrun = 8,       // timing violation / cycle overrun
  kEncoderFault = 9,        // sensor frame's encoder fault flag
  kTorqueSensorFault = 10,  // sensor frame's torque sensor fault flag
};
constexpr uint8_t kFaultCodeMax = 10;

// Bits of STATUS page 0 byte 3.
enum class ActiveLimit : uint8_t {
  kTorque = 0x01,
  kVelocity = 0x02,
  kPosition = 0x04,
};

// STATUS multiplexer (byte 6 bits 4-7).
enum class StatusPage : uint8_t {
  kDrive = 0,
  kTiming = 1,
};

// CANopen EMCY error codes this project sends. The EMCY decoder accepts any
// u16 (the CANopen space is open); to_string names the known ones.
enum class EmcyCode : uint16_t {
  kNoError = 0x0000,  // also "error reset"
  kCurrent = 0x2310,
  kHardware = 0x5000,
  kSoftware = 0x6000,
  kSoftwareInternal = 0x6100,
  kSensor = 0x7300,
  kCommunication = 0x8100,
  kLifeguard = 0x8130,  // heartbeat / cyclic frame missing
  kBusOffRecovered = 0x8140,
  kProtocol = 0x8200,
  kVelocityController = 0x8400,
  kPositionController = 0x8500,
};

// The EMCY error code and CANopen error register a fault is reported with.
EmcyCode emcy_code_for(FaultCode fault) noexcept;
uint8_t error_register_for(FaultCode fault) noexcept;

// Range checks for bytes read off the wire.
bool is_valid_nmt_command(uint8_t v) noexcept;
bool is_valid_nmt_state(uint8_t v) noexcept;
constexpr bool is_valid_drive_state(uint8_t v) noexcept { return v <= kDriveStateMax; }
constexpr bool is_valid_fault_code(uint8_t v) noexcept { return v <= kFaultCodeMax; }

// Names never return nullptr; an out-of-range value gives "unknown".
const char* to_string(NmtCommand v) noexcept;
const char* to_string(NmtState v) noexcept;
const char* to_string(DriveState v) noexcept;
const char* to_string(FaultCode v) noexcept;
const char* to_string(ActiveLimit v) noexcept;  // one bit
const char* to_string(StatusPage v) noexcept;
const char* to_string(EmcyCode v) noexcept;

}  // namespace mrm
