// SPDX-License-Identifier: Apache-2.0
// The value tables of the wire, declared once: every enumeration a frame
// carries, with its wire value, its name and what it means. enums.h makes the
// C++ enums of them, enums.cc their names and range checks, and
// `mrm-wire-gen` the DBC's VAL_ tables and PROTOCOL.md's value columns
// (tests/tools/mrm_wire_gen/wire_generated_test.sh keeps the committed files in step).
//
// Numbers are wire values: append, never renumber. Names are snake_case with
// no spaces (they are the DBC's VAL_ descriptions and the tools' log words).
#pragma once

// X(enumerator, value, "name", "meaning")
#define MRM_WIRE_NMT_COMMANDS(X)                                              \
  X(kStart, 1, "start", "-> operational")                                     \
  X(kStop, 2, "stop", "-> stopped")                                           \
  X(kEnterPreOperational, 128, "enter_pre_operational", "-> pre-operational") \
  X(kResetNode, 129, "reset_node", "reboot the node; clears a latched fault") \
  X(kResetCommunication, 130, "reset_communication", "-> boot-up")            \
  X(kEnterIdentification, 144, "enter_identification",                        \
    "pre-operational -> identification (firmware/module/identification_mode.h)")

#define MRM_WIRE_NMT_STATES(X)                                   \
  X(kBootUp, 0, "boot_up", "sent once after (re)boot")           \
  X(kStopped, 4, "stopped", "no cyclic frames, amplifier off")   \
  X(kOperational, 5, "operational", "cyclic frames, may enable") \
  X(kPreOperational, 127, "pre_operational", "heartbeat only, amplifier off")

// CiA 402-like drive state. "Switched On" and "Quick Stop Active" are not used:
// the joint goes from ready (pre-operational) straight to operation enabled.
#define MRM_WIRE_DRIVE_STATES(X)                                                     \
  X(kNotReady, 0, "not_ready", "booting")                                            \
  X(kSwitchOnDisabled, 1, "switch_on_disabled", "NMT stopped")                       \
  X(kReadyToSwitchOn, 2, "ready_to_switch_on", "NMT pre-operational, amplifier off") \
  X(kOperationEnabled, 3, "operation_enabled", "NMT operational, torque applied")    \
  X(kFaultReaction, 4, "fault_reaction",                                             \
    "a latched fault's damping fallback drives the amplifier")                       \
  X(kFault, 5, "fault", "torque off, latched until NMT reset node")                  \
  X(kIdentification, 6, "identification",                                            \
    "NMT operational, the identification excitation drives the amplifier")

// Project fault codes (STATUS page 0 byte 1, EMCY byte 3), with the CANopen
// EMCY error code (an MRM_WIRE_EMCY_CODES enumerator) and error register bits
// (CiA 301) each is reported with.
// X(enumerator, value, "name", emcy code, error register, "meaning")
#define MRM_WIRE_FAULT_CODES(X)                                                                   \
  X(kNone, 0, "none", kNoError, 0x00, "no fault (the EMCY of an error reset)")                    \
  X(kSensorTimeout, 1, "sensor_timeout", kLifeguard, 0x11,                                        \
    "no valid sensor frame for N cycles; detail: the periods counted")                            \
  X(kSensorInvalid, 2, "sensor_invalid", kProtocol, 0x11,                                         \
    "CRC / alive counter / range failures for N cycles")                                          \
  X(kNonFinite, 3, "non_finite", kSoftwareInternal, 0x01, "NaN or inf in the control law")        \
  X(kPositionLimit, 4, "position_limit", kPositionController, 0x21, "position outside its limit") \
  X(kVelocityLimit, 5, "velocity_limit", kVelocityController, 0x21, "velocity outside its limit") \
  X(kSyncLost, 6, "sync_lost", kCommunication, 0x11,                                              \
    "detail 0: no SYNC for sync_timeout_s, 1: the SYNC counter went back (master restart)")       \
  X(kBusOff, 7, "bus_off", kBusOffRecovered, 0x11,                                                \
    "the controller went bus-off; EMCY tried at once (detail 0), sent on recovery (detail 1)")    \
  X(kTimingOverrun, 8, "timing_overrun", kSoftware, 0x01,                                         \
    "real-time mode: N periods in a row skipped (overruns); detail: the count")                   \
  X(kEncoderFault, 9, "encoder_fault", kSensor, 0x01, "the sensor frame's encoder fault flag")    \
  X(kTorqueSensorFault, 10, "torque_sensor_fault", kSensor, 0x01,                                 \
    "the sensor frame's torque sensor fault flag")                                                \
  X(kSensorFrozen, 11, "sensor_frozen", kSensor, 0x01,                                            \
    "torque reading bit-identical in N valid samples (frozen sensor); detail: N")                 \
  X(kDuplicateNode, 12, "duplicate_node", kCanIdCollision, 0x11,                                  \
    "valid frames on its own transmit ids it did not send: another node has its id; "             \
    "detail: the frames counted")                                                                 \
  X(kAuthFailures, 13, "auth_failures", kCommunication, 0x11,                                     \
    "authenticated bus: a run of frames that failed authentication (kAuthFailFrames within "      \
    "kAuthFailWindowCycles); reported, not latched; detail: the count")

// Bits of STATUS page 0 byte 3.
#define MRM_WIRE_ACTIVE_LIMITS(X)                                        \
  X(kTorque, 0x01, "torque_limit", "the command is at its torque limit") \
  X(kVelocity, 0x02, "velocity_limit", "the velocity limit acts")        \
  X(kPosition, 0x04, "position_limit", "the position limit acts")

// STATUS multiplexer (byte 6 bits 4-7).
#define MRM_WIRE_STATUS_PAGES(X)                                \
  X(kDrive, 0, "drive", "drive state, fault, limits, counters") \
  X(kTiming, 1, "timing", "the real-time loop's latencies")

// CANopen EMCY error codes this project sends: the fault codes' above, each
// one some fault's (enums.h checks). The EMCY decoder accepts any u16 (the
// CANopen space is open); to_string names these.
#define MRM_WIRE_EMCY_CODES(X)                                                           \
  X(kNoError, 0x0000, "no_error", "error reset")                                         \
  X(kSoftware, 0x6000, "software", "device software")                                    \
  X(kSoftwareInternal, 0x6100, "software_internal", "internal software")                 \
  X(kSensor, 0x7300, "sensor", "sensor")                                                 \
  X(kCommunication, 0x8100, "communication", "communication")                            \
  X(kLifeguard, 0x8130, "lifeguard", "heartbeat / cyclic frame missing")                 \
  X(kBusOffRecovered, 0x8140, "bus_off_recovered", "recovered from bus-off")             \
  X(kCanIdCollision, 0x8150, "can_id_collision", "CAN-ID collision")                     \
  X(kProtocol, 0x8200, "protocol_error", "protocol error")                               \
  X(kVelocityController, 0x8400, "velocity_controller", "velocity controller (CiA 402)") \
  X(kPositionController, 0x8500, "position_controller", "position controller (CiA 402)")

// CANopen error register bits (CiA 301 object 0x1001).
#define MRM_WIRE_ERROR_REGISTER_BITS(X)           \
  X(kErrRegGeneric, 0x01, "generic")              \
  X(kErrRegCurrent, 0x02, "current")              \
  X(kErrRegVoltage, 0x04, "voltage")              \
  X(kErrRegTemperature, 0x08, "temperature")      \
  X(kErrRegCommunication, 0x10, "communication")  \
  X(kErrRegDeviceProfile, 0x20, "device_profile") \
  X(kErrRegManufacturer, 0x80, "manufacturer")
