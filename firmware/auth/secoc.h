// SPDX-License-Identifier: Apache-2.0
// Authenticated frames on a CAN FD bus (SecOC style): the layouts are the
// wire table's (wire_table.h, auth_dlc and auth_signals; PROTOCOL.md,
// "Authentication"). A sender encodes a frame as on any FD bus, then
// hrt_protect() lengthens it to auth_dlc, fills the freshness fields the
// layout carries (SYNC: Epoch; NMT: Epoch, Sequence) and ends it in the
// truncated CMAC. A receiver checks it with hrt_verify() against the
// freshness it expects and decodes the plain FD frame that gives back; a
// frame that fails is never decoded.
//
// The freshness value is (epoch, counter): the master's boot epoch and, for
// the per-cycle frames, the SYNC counter of the cycle (their Cycle byte is
// its truncation); for NMT the master's NMT sequence. Who accepts which
// freshness (monotonic SYNC, an epoch never going back) is the receiver's
// rule (firmware/module, sim_bus, master), not this file's.
//
// HARD-REAL-TIME: everything here is noexcept, allocation-free and O(frame).
#pragma once

#include <cstdint>

#include "firmware/auth/cmac.h"
#include "firmware/ports/can_frame.h"
#include "firmware/protocol/wire_table.h"

namespace mrm::auth {

struct Freshness {
  uint32_t epoch = 0;
  uint32_t counter = 0;  // SYNC counter of the cycle; NMT: the sequence
};

// The authenticated layout of the frame with this id; nullptr when the frame
// is never authenticated (MOTOR, STATUS, HEARTBEAT) or the id is no frame.
const wire::Message* auth_layout(uint32_t can_id) noexcept;

// f: an FD frame of its message's fd_dlc, as the codec wrote it. False (f
// untouched) when it has no authenticated layout, another length, or the key
// is missing; false with f's unused tail zeroed if mbedTLS fails.
bool hrt_protect(CanFrame* f, const Cmac& key, Freshness fv) noexcept;

// The freshness a SYNC (Epoch, Counter) or NMT (Epoch, Sequence) frame
// carries, read before it is verified; false for other frames or lengths.
bool carried_freshness(const CanFrame& f, Freshness* fv) noexcept;

// kWrongLength: not the authenticated length (nor FD); kNotProtected: an id
// without an authenticated layout; kBadMac: the tag differs (a forgery, a
// replay under another freshness, or another key), or there is no key.
enum class AuthResult : uint8_t { kOk, kWrongLength, kNotProtected, kBadMac };

// On kOk, *plain is f cut to its fd_dlc (for the codec); else untouched.
AuthResult hrt_verify(const CanFrame& f, const Cmac& key, Freshness fv, CanFrame* plain) noexcept;

// The full SYNC counter a per-cycle frame's Cycle byte stands for: the
// latest counter <= now whose low byte it is (EMCY, read by the master).
constexpr uint32_t counter_for_cycle_byte(uint32_t now, uint8_t cycle) noexcept {
  return now - static_cast<uint8_t>(static_cast<uint8_t>(now) - cycle);
}

}  // namespace mrm::auth
