// SPDX-License-Identifier: Apache-2.0
// mrm-trace inject's plan: which frame goes on the bus at which SYNC.
//
// One injection per line, `#` comments and blank lines skipped:
//
//   SYNC NAME FRAME
//   1500 sensor_bad_length 181#0011223344   a literal frame (cansend syntax)
//   1530 sensor_bad_crc    badcrc:181       the last frame seen on 0x181, last byte inverted
//   1560 sensor_stale      replay:181       the last frame seen on 0x181, sent again as it was
//
// SYNC is the full SYNC counter of the cycle in which the frame goes out
// (right after that SYNC is seen); lines must not go backwards. NAME is a
// label for the log ([A-Za-z0-9_.-]). `badcrc:` inverts the last data byte,
// where the protocol's E2E CRC sits (PROTOCOL.md), so the receiver sees a
// frame of the right id and length whose check fails.
//
// Why a tool and not cansend in a shell loop: a process start inside
// user-mode Linux costs tens of ms of wall time, during which a lock-step
// bench runs an unknown number of cycles; a plan paced on the bus's own SYNC
// lands at the same cycles on any host.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/ports/can_frame.h"

namespace mrm::trace {

struct Injection {
  enum class Kind { kLiteral, kReplay, kBadCrc };
  uint32_t sync = 0;
  std::string name;
  Kind kind = Kind::kLiteral;
  CanFrame frame;       // kLiteral
  uint32_t source = 0;  // kReplay / kBadCrc: the id whose last frame is used
  int line = 0;         // 1-based, for messages
};

// False with *error = "LINE: what" on the first bad line.
bool parse_inject_plan(std::string_view text, std::vector<Injection>* out, std::string* error);

// The frame to send for `inj`, given the last frame seen on its source id
// (nullptr: none seen yet). False when a replay/badcrc has no source frame yet
// or the source frame has no data byte to corrupt.
bool injection_frame(const Injection& inj, const CanFrame* last_seen, CanFrame* out);

}  // namespace mrm::trace
