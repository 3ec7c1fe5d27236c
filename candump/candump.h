// SPDX-License-Identifier: Apache-2.0
// mrm_candump: read and write can-utils log lines, the format of `candump -l`
// / `candump -L` and the input of `canplayer`:
//
//   (1436509052.249713) vcan0 123#DEADBEEF        classic, 11-bit id (3 hex digits)
//   (1436509052.249713000) can1 12345678#00       29-bit id (8 hex digits), -N: 9 decimals
//   (1436509052.249713)  vcan0 123#R  / 123#R7    remote frame, optional length digit
//   (1436509052.249713) vcan0 123##3112233        CAN FD: flags nibble, then data
//   (1436509052.249713) vcan0 20000004#0004000000000000   error frame (CAN_ERR_FLAG id)
//   (1436509052.249713) vcan0 123#1122334455667788_9      classic 8 bytes, raw DLC 9..F
//
// Runs of spaces between fields are accepted (candump right-aligns interface
// names), as are `.` separators between data bytes (cansend syntax), a
// trailing direction token `R` / `T` (`candump -x`) and CRLF line ends.
// Blank lines, `#` comments and `DROPCOUNT:` lines (`candump -d`) are skipped.
// Anything else that is not a frame is an error naming the 1-based line.
//
// Not for the control path: it allocates (strings, vectors). The frames are
// the firmware's mrm::CanFrame, so a decoded line feeds firmware/protocol
// directly (error frames: kFlagError, id = CAN_ERR_* class bits without
// CAN_ERR_FLAG, as hal/ delivers them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/ports/can_frame.h"

namespace mrm {
namespace candump {

inline constexpr uint32_t kErrFlag = 0x20000000;  // CAN_ERR_FLAG in an 8-digit id
inline constexpr uint8_t kFdBrs = 0x1;            // CANFD_BRS in the flags nibble
inline constexpr uint8_t kFdEsi = 0x2;            // CANFD_ESI
inline constexpr uint8_t kFdFdf = 0x4;            // CANFD_FDF (written by current can-utils)

struct Entry {
  int64_t sec = 0;
  uint32_t frac = 0;        // the decimals as written (µs for 6 digits, ns for 9)
  uint8_t frac_digits = 6;  // 6 (default) or 9 (candump -N)
  std::string iface;
  CanFrame frame;
  uint8_t fd_flags = 0;  // the nibble after "##" as written (FD frames only)
  uint8_t len8_dlc = 0;  // raw DLC 9..15 of a classic 8-byte frame ("_X"), else 0
  char direction = 0;    // 'R' / 'T' when candump -x wrote it, else 0
  int line = 0;          // 1-based line it came from (0 when built in code)

  int64_t timestamp_ns() const;
};

struct Error {
  int line = 0;  // 1-based
  std::string message;
};

// Text of "id#data" alone (cansend syntax, also used by mrm-trace filters).
// On failure *error says why; *out is untouched.
bool parse_frame(std::string_view text, CanFrame* out, uint8_t* fd_flags, uint8_t* len8_dlc,
                 std::string* error);

enum class LineStatus { kFrame, kSkipped, kError };

// One line (without or with its '\n'). kFrame fills *out; kError fills *error.
LineStatus parse_line(std::string_view line, int line_no, Entry* out, Error* error);

struct ParseResult {
  std::vector<Entry> entries;
  std::vector<Error> errors;  // in line order
  size_t skipped = 0;         // blank, comment and DROPCOUNT lines
  bool ok() const { return errors.empty(); }
};

// Every line of a log; keeps going after an error (up to max_errors of them).
ParseResult parse(std::string_view text, size_t max_errors = 100);
// Same for a file; an unreadable file is one error with line 0.
ParseResult parse_file(const std::string& path, size_t max_errors = 100);

// "123#DEADBEEF" exactly as can-utils' sprint_canframe writes it (upper case,
// 3 / 8 digit ids, "R<len>", "##<nibble>", "_<dlc>").
std::string format_frame(const CanFrame& f, uint8_t fd_flags = kFdFdf, uint8_t len8_dlc = 0);
// "(0000000001.000002) vcan0 123#11" (no '\n'), the candump -l line; the
// timestamp with the entry's frac_digits, the seconds zero-padded to 10.
std::string format_line(const Entry& e);

// True when len is a length a CAN FD frame can have (0..8, 12, 16, 20, 24, 32, 48, 64).
bool valid_fd_len(size_t len);

}  // namespace candump
}  // namespace mrm
