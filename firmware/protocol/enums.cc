#include "firmware/protocol/enums.h"

#include "firmware/protocol/wire_format.h"

namespace mrm {

EmcyCode emcy_code_for(FaultCode fault) noexcept {
  switch (fault) {
    case FaultCode::kNone:
      return EmcyCode::kNoError;
    case FaultCode::kSensorTimeout:
      return EmcyCode::kLifeguard;
    case FaultCode::kSensorInvalid:
      return EmcyCode::kProtocol;
    case FaultCode::kNonFinite:
      return EmcyCode::kSoftwareInternal;
    case FaultCode::kPositionLimit:
      return EmcyCode::kPositionController;
    case FaultCode::kVelocityLimit:
      return EmcyCode::kVelocityController;
    case FaultCode::kSyncLost:
      return EmcyCode::kCommunication;
    // Nothing can be sent while bus-off, so the EMCY goes out after recovery.
    case FaultCode::kBusOff:
      return EmcyCode::kBusOffRecovered;
    case FaultCode::kTimingOverrun:
      return EmcyCode::kSoftware;
    case FaultCode::kEncoderFault:
      return EmcyCode::kSensor;
    case FaultCode::kTorqueSensorFault:
      return EmcyCode::kSensor;
  }
  return EmcyCode::kSoftware;
}

uint8_t error_register_for(FaultCode fault) noexcept {
  switch (fault) {
    case FaultCode::kNone:
      return 0;
    case FaultCode::kSensorTimeout:
    case FaultCode::kSensorInvalid:
    case FaultCode::kSyncLost:
    case FaultCode::kBusOff:
      return wire::kErrRegGeneric | wire::kErrRegCommunication;
    case FaultCode::kPositionLimit:
    case FaultCode::kVelocityLimit:
      return wire::kErrRegGeneric | wire::kErrRegDeviceProfile;
    case FaultCode::kNonFinite:
    case FaultCode::kTimingOverrun:
    case FaultCode::kEncoderFault:
    case FaultCode::kTorqueSensorFault:
      return wire::kErrRegGeneric;
  }
  return wire::kErrRegGeneric;
}

bool is_valid_nmt_command(uint8_t v) noexcept {
  return v == 1 || v == 2 || v == 128 || v == 129 || v == 130;
}

bool is_valid_nmt_state(uint8_t v) noexcept { return v == 0 || v == 4 || v == 5 || v == 127; }

const char* to_string(NmtCommand v) noexcept {
  switch (v) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter_pre_operational";
    case NmtCommand::kResetNode:
      return "reset_node";
    case NmtCommand::kResetCommunication:
      return "reset_communication";
  }
  return "unknown";
}

const char* to_string(NmtState v) noexcept {
  switch (v) {
    case NmtState::kBootUp:
      return "boot_up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre_operational";
  }
  return "unknown";
}

const char* to_string(DriveState v) noexcept {
  switch (v) {
    case DriveState::kNotReady:
      return "not_ready";
    case DriveState::kSwitchOnDisabled:
      return "switch_on_disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready_to_switch_on";
    case DriveState::kOperationEnabled:
      return "operation_enabled";
    case DriveState::kFaultReaction:
      return "fault_reaction";
    case DriveState::kFault:
      return "fault";
  }
  return "unknown";
}

const char* to_string(FaultCode v) noexcept {
  switch (v) {
    case FaultCode::kNone:
      return "none";
    case FaultCode::kSensorTimeout:
      return "sensor_timeout";
    case FaultCode::kSensorInvalid:
      return "sensor_invalid";
    case FaultCode::kNonFinite:
      return "non_finite";
    case FaultCode::kPositionLimit:
      return "position_limit";
    case FaultCode::kVelocityLimit:
      return "velocity_limit";
    case FaultCode::kSyncLost:
      return "sync_lost";
    case FaultCode::kBusOff:
      return "bus_off";
    case FaultCode::kTimingOverrun:
      return "timing_overrun";
    case FaultCode::kEncoderFault:
      return "encoder_fault";
    case FaultCode::kTorqueSensorFault:
      return "torque_sensor_fault";
  }
  return "unknown";
}

const char* to_string(ActiveLimit v) noexcept {
  switch (v) {
    case ActiveLimit::kTorque:
      return "torque_limit";
    case ActiveLimit::kVelocity:
      return "velocity_limit";
    case ActiveLimit::kPosition:
      return "position_limit";
  }
  return "unknown";
}

const char* to_string(StatusPage v) noexcept {
  switch (v) {
    case StatusPage::kDrive:
      return "drive";
    case StatusPage::kTiming:
      return "timing";
  }
  return "unknown";
}

const char* to_string(EmcyCode v) noexcept {
  switch (v) {
    case EmcyCode::kNoError:
      return "no_error";
    case EmcyCode::kCurrent:
      return "current";
    case EmcyCode::kHardware:
      return "device_hardware";
    case EmcyCode::kSoftware:
      return "software";
    case EmcyCode::kSoftwareInternal:
      return "software_internal";
    case EmcyCode::kSensor:
      return "sensor";
    case EmcyCode::kCommunication:
      return "communication";
    case EmcyCode::kLifeguard:
      return "lifeguard";
    case EmcyCode::kBusOffRecovered:
      return "bus_off_recovered";
    case EmcyCode::kProtocol:
      return "protocol_error";
    case EmcyCode::kVelocityController:
      return "velocity_controller";
    case EmcyCode::kPositionController:
      return "position_controller";
  }
  return "unknown";
}

}  // namespace mrm
