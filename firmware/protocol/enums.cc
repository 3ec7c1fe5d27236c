// SPDX-License-Identifier: Apache-2.0
#include "firmware/protocol/enums.h"

#include "firmware/protocol/wire_format.h"

namespace mrm {

#define MRM_WIRE_CASE_NAME(T, e, v, name) \
  case T::e:                              \
    return name;

EmcyCode emcy_code_for(FaultCode fault) noexcept {
  switch (fault) {
#define MRM_FAULT_EMCY(e, v, name, emcy, reg, ...) \
  case FaultCode::e:                               \
    return EmcyCode::emcy;
    MRM_WIRE_FAULT_CODES(MRM_FAULT_EMCY)
#undef MRM_FAULT_EMCY
  }
  return EmcyCode::kSoftware;
}

uint8_t error_register_for(FaultCode fault) noexcept {
  switch (fault) {
#define MRM_FAULT_REGISTER(e, v, name, emcy, reg, ...) \
  case FaultCode::e:                                   \
    return reg;
    MRM_WIRE_FAULT_CODES(MRM_FAULT_REGISTER)
#undef MRM_FAULT_REGISTER
  }
  return wire::kErrRegGeneric;
}

bool is_valid_nmt_command(uint8_t v) noexcept {
#define MRM_IS(e, value, ...) || v == (value)
  return false MRM_WIRE_NMT_COMMANDS(MRM_IS);
}

bool is_valid_nmt_state(uint8_t v) noexcept { return false MRM_WIRE_NMT_STATES(MRM_IS); }
#undef MRM_IS

#define MRM_TO_STRING(T, TABLE)         \
  const char* to_string(T v) noexcept { \
    switch (v) { TABLE(MRM_CASE_##T) }  \
    return "unknown";                   \
  }
#define MRM_CASE_NmtCommand(e, v, name, ...) MRM_WIRE_CASE_NAME(NmtCommand, e, v, name)
#define MRM_CASE_NmtState(e, v, name, ...) MRM_WIRE_CASE_NAME(NmtState, e, v, name)
#define MRM_CASE_DriveState(e, v, name, ...) MRM_WIRE_CASE_NAME(DriveState, e, v, name)
#define MRM_CASE_FaultCode(e, v, name, ...) MRM_WIRE_CASE_NAME(FaultCode, e, v, name)
#define MRM_CASE_ActiveLimit(e, v, name, ...) MRM_WIRE_CASE_NAME(ActiveLimit, e, v, name)
#define MRM_CASE_StatusPage(e, v, name, ...) MRM_WIRE_CASE_NAME(StatusPage, e, v, name)
#define MRM_CASE_EmcyCode(e, v, name, ...) MRM_WIRE_CASE_NAME(EmcyCode, e, v, name)
MRM_TO_STRING(NmtCommand, MRM_WIRE_NMT_COMMANDS)
MRM_TO_STRING(NmtState, MRM_WIRE_NMT_STATES)
MRM_TO_STRING(DriveState, MRM_WIRE_DRIVE_STATES)
MRM_TO_STRING(FaultCode, MRM_WIRE_FAULT_CODES)
MRM_TO_STRING(ActiveLimit, MRM_WIRE_ACTIVE_LIMITS)
MRM_TO_STRING(StatusPage, MRM_WIRE_STATUS_PAGES)
MRM_TO_STRING(EmcyCode, MRM_WIRE_EMCY_CODES)

}  // namespace mrm
