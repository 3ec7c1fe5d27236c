// SPDX-License-Identifier: Apache-2.0
// End-to-end protection: CRC-8H2F over (data ID, payload) and a 4-bit alive
// counter, after AUTOSAR E2E Profile 2. The data ID is the frame's 11-bit CAN
// id as 2 bytes little endian, so a frame that arrives under another id (a
// wrong sender, a mis-routed gateway) fails the CRC even if its bytes are intact.
// Timeouts are the receiver's job (the joint controller's supervision).
#pragma once

#include "firmware/util/named_enum.h"

#include <cstddef>
#include <cstdint>

#include "firmware/protocol/wire_format.h"

namespace mrm {

// CRC-8H2F register update without init or final xor, for chaining.
uint8_t crc8h2f_update(uint8_t crc, const uint8_t* data, size_t n) noexcept;

// Full CRC-8H2F: poly 0x2F, init 0xFF, xorout 0xFF. Check value ("123456789") 0xDF.
uint8_t crc8h2f(const uint8_t* data, size_t n) noexcept;

// The E2E CRC of a frame: CRC-8H2F over [id & 0xFF, id >> 8, payload[0..n)].
uint8_t e2e_crc(uint32_t can_id, const uint8_t* payload, size_t n) noexcept;

// kFirst: the first counter after construction/reset, accepted, now in step;
// kOk: advanced by exactly 1; kOkLost: by 2..max_delta, accepted, lost()
// frames missing; kRepeated: the same counter again, rejected;
// kWrongSequence: jumped further or went backwards, rejected, re-anchored;
// kInvalid: counter > 15, rejected, state unchanged.
// clang-format off
#define MRM_ALIVE_RESULTS(C)          \
  C(kFirst, "first")                  \
  C(kOk, "ok")                        \
  C(kOkLost, "ok_lost")               \
  C(kRepeated, "repeated")            \
  C(kWrongSequence, "wrong_sequence") \
  C(kInvalid, "invalid")
// clang-format on
MRM_NAMED_ENUM(AliveResult, MRM_ALIVE_RESULTS)

// Whether the check refuses the frame (stale, out of sequence, invalid counter).
constexpr bool refuses(AliveResult r) noexcept {
  return r == AliveResult::kRepeated || r == AliveResult::kWrongSequence ||
         r == AliveResult::kInvalid;
}

// Receiver-side alive counter supervision for one sender. Fixed size, no heap.
//
// delta = (counter - last) mod 16. 1 is in sequence; 2..max_delta means frames
// were lost but this one is fresh, so it is accepted (kOkLost); 0 means the
// sender repeated itself (stuck or replayed) and is rejected. A larger delta is
// rejected and remembered as a candidate: if the next frame follows the
// candidate, the sequence restarts there (a sender reset costs one frame); if it
// follows the old reference, the stray frame is forgotten (a replayed or
// injected frame costs no genuine one).
// max_delta is clamped to 1..7: with 16 counter values, a delta of 8 or more is
// indistinguishable from a frame that went backwards (reordering).
class AliveCounterCheck {
 public:
  static constexpr uint8_t kDefaultMaxDelta = 3;  // up to 2 consecutive lost frames
  static constexpr uint8_t kMaxMaxDelta = (wire::kAliveMax + 1) / 2 - 1;

  explicit constexpr AliveCounterCheck(uint8_t max_delta = kDefaultMaxDelta) noexcept
      : max_delta_(max_delta < 1 ? 1 : (max_delta > kMaxMaxDelta ? kMaxMaxDelta : max_delta)) {}

  AliveResult check(uint8_t counter) noexcept;

  // Forget the reference: the next counter gives kFirst. Call when the sender
  // is known to restart (NMT reset, timeout).
  void reset() noexcept {
    synced_ = false;
    have_candidate_ = false;
  }

  bool synced() const noexcept { return synced_; }
  uint8_t last() const noexcept { return last_; }
  uint8_t max_delta() const noexcept { return max_delta_; }
  // Frames missing before the last kOkLost (0 otherwise).
  uint8_t lost() const noexcept { return lost_; }

 private:
  uint8_t max_delta_;
  uint8_t last_ = 0;
  uint8_t lost_ = 0;
  uint8_t candidate_ = 0;  // out-of-sequence counter that may start a new sequence
  bool have_candidate_ = false;
  bool synced_ = false;
};

// The counter's arithmetic is modulo kAliveMax + 1 by masking.
static_assert((wire::kAliveMax & (wire::kAliveMax + 1)) == 0, "alive counter range 0..2^n-1");

// The sender side: 0,1,..,15,0,...
class AliveCounter {
 public:
  uint8_t next() noexcept {
    const uint8_t v = value_;
    value_ = static_cast<uint8_t>((value_ + 1) & wire::kAliveMax);
    return v;
  }
  void reset() noexcept { value_ = 0; }

 private:
  uint8_t value_ = 0;
};

}  // namespace mrm
