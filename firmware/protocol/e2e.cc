// SPDX-License-Identifier: Apache-2.0
#include "firmware/protocol/e2e.h"

#include "firmware/protocol/wire_format.h"

namespace mrm {
namespace {

// 256-entry table built at compile time: constant-initialised, no dynamic init.
struct CrcTable {
  uint8_t v[256];
};

constexpr CrcTable make_table() {
  CrcTable t{};
  for (int i = 0; i < 256; ++i) {
    uint8_t c = static_cast<uint8_t>(i);
    for (int b = 0; b < 8; ++b) {
      c = (c & 0x80) ? static_cast<uint8_t>((c << 1) ^ wire::kCrcPoly)
                     : static_cast<uint8_t>(c << 1);
    }
    t.v[i] = c;
  }
  return t;
}

constexpr CrcTable kTable = make_table();

}  // namespace

uint8_t crc8h2f_update(uint8_t crc, const uint8_t* data, size_t n) noexcept {
  for (size_t i = 0; i < n; ++i) crc = kTable.v[crc ^ data[i]];
  return crc;
}

uint8_t crc8h2f(const uint8_t* data, size_t n) noexcept {
  return static_cast<uint8_t>(crc8h2f_update(wire::kCrcInit, data, n) ^ wire::kCrcXorOut);
}

uint8_t e2e_crc(uint32_t can_id, const uint8_t* payload, size_t n) noexcept {
  const uint8_t data_id[2] = {static_cast<uint8_t>(can_id & 0xFF),
                              static_cast<uint8_t>((can_id >> 8) & 0xFF)};
  uint8_t crc = crc8h2f_update(wire::kCrcInit, data_id, 2);
  crc = crc8h2f_update(crc, payload, n);
  return static_cast<uint8_t>(crc ^ wire::kCrcXorOut);
}

AliveResult AliveCounterCheck::check(uint8_t counter) noexcept {
  if (counter > wire::kAliveMax) return AliveResult::kInvalid;
  lost_ = 0;
  if (!synced_) {
    synced_ = true;
    last_ = counter;
    return AliveResult::kFirst;
  }
  const uint8_t delta = static_cast<uint8_t>((counter - last_) & wire::kAliveMax);
  if (delta == 0) return AliveResult::kRepeated;  // keep the reference
  if (delta <= max_delta_) {
    last_ = counter;
    have_candidate_ = false;
    lost_ = static_cast<uint8_t>(delta - 1);
    return delta == 1 ? AliveResult::kOk : AliveResult::kOkLost;
  }
  // Out of sequence. A restarted sender continues from here, a replayed or
  // injected old frame does not: move the reference only when the next frame
  // follows this one, so a single stray frame never costs a genuine one.
  if (have_candidate_ && static_cast<uint8_t>((counter - candidate_) & wire::kAliveMax) == 1) {
    last_ = counter;
    have_candidate_ = false;
    return AliveResult::kOk;
  }
  candidate_ = counter;
  have_candidate_ = true;
  return AliveResult::kWrongSequence;
}

}  // namespace mrm
