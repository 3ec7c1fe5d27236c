// SPDX-License-Identifier: Apache-2.0
// Enumerations carried on the wire, with names for tools and logs. Their values
// and names are declared once, in wire_values.h; the to_string names are the
// VAL_ descriptions in config/mrm.dbc (generated from the same table).
#pragma once

#include <cstdint>

#include "firmware/protocol/wire_values.h"

namespace mrm {

#define MRM_WIRE_ENUMERATOR(e, v, ...) e = v,

// NMT command byte (CiA 301).
enum class NmtCommand : uint8_t { MRM_WIRE_NMT_COMMANDS(MRM_WIRE_ENUMERATOR) };

// NMT state as sent in the heartbeat (CiA 301).
enum class NmtState : uint8_t { MRM_WIRE_NMT_STATES(MRM_WIRE_ENUMERATOR) };

// CiA 402-like drive state (wire_values.h).
enum class DriveState : uint8_t { MRM_WIRE_DRIVE_STATES(MRM_WIRE_ENUMERATOR) };

// Project fault codes (STATUS page 0 byte 1, EMCY byte 3).
enum class FaultCode : uint8_t { MRM_WIRE_FAULT_CODES(MRM_WIRE_ENUMERATOR) };

// Bits of STATUS page 0 byte 3.
enum class ActiveLimit : uint8_t { MRM_WIRE_ACTIVE_LIMITS(MRM_WIRE_ENUMERATOR) };

// STATUS multiplexer (byte 6 bits 4-7).
enum class StatusPage : uint8_t { MRM_WIRE_STATUS_PAGES(MRM_WIRE_ENUMERATOR) };

// CANopen EMCY error codes this project sends. The EMCY decoder accepts any
// u16 (the CANopen space is open); to_string names the known ones.
enum class EmcyCode : uint16_t { MRM_WIRE_EMCY_CODES(MRM_WIRE_ENUMERATOR) };

#undef MRM_WIRE_ENUMERATOR

// The largest value of the dense enumerations (0..max), for range checks.
namespace detail {
template <typename... T>
constexpr uint32_t max_of(T... v) {
  uint32_t m = 0;
  ((m = static_cast<uint32_t>(v) > m ? static_cast<uint32_t>(v) : m), ...);
  return m;
}
}  // namespace detail
#define MRM_WIRE_VALUE(e, v, ...) , v
constexpr uint8_t kDriveStateMax =
    static_cast<uint8_t>(detail::max_of(0 MRM_WIRE_DRIVE_STATES(MRM_WIRE_VALUE)));
constexpr uint8_t kFaultCodeMax =
    static_cast<uint8_t>(detail::max_of(0 MRM_WIRE_FAULT_CODES(MRM_WIRE_VALUE)));
constexpr uint8_t kStatusPageMax =
    static_cast<uint8_t>(detail::max_of(0 MRM_WIRE_STATUS_PAGES(MRM_WIRE_VALUE)));
#define MRM_WIRE_ONE(e, v, ...) +1
static_assert(kDriveStateMax + 1 == 0 MRM_WIRE_DRIVE_STATES(MRM_WIRE_ONE),
              "drive states are 0..max");
static_assert(kFaultCodeMax + 1 == 0 MRM_WIRE_FAULT_CODES(MRM_WIRE_ONE), "fault codes are 0..max");
static_assert(kStatusPageMax + 1 == 0 MRM_WIRE_STATUS_PAGES(MRM_WIRE_ONE),
              "status pages are 0..max");
#undef MRM_WIRE_ONE
#undef MRM_WIRE_VALUE

// Every EMCY code is some fault's (emcy_code_for): the project sends no other.
#define MRM_WIRE_FAULT_EMCY(e, v, name, emcy, ...) || code == EmcyCode::emcy
constexpr bool is_fault_emcy_code(EmcyCode code) {
  return false MRM_WIRE_FAULT_CODES(MRM_WIRE_FAULT_EMCY);
}
#undef MRM_WIRE_FAULT_EMCY
#define MRM_WIRE_EMCY_SENT(e, ...) &&is_fault_emcy_code(EmcyCode::e)
static_assert(true MRM_WIRE_EMCY_CODES(MRM_WIRE_EMCY_SENT), "an EMCY code no fault sends");
#undef MRM_WIRE_EMCY_SENT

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
