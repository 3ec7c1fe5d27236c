// SPDX-License-Identifier: Apache-2.0
// Decodes one logged frame through the protocol codec (names, units, E2E
// status) and cross-checks it against config/mrm.dbc: the same frame decoded
// through mrm_dbc must give the same value for every signal. Used by
// `mrm-trace decode`. No allocation per frame: DBC signals are looked up once
// per id and read with dbc::extract_raw; text goes into a caller's buffer.
#pragma once

#include "firmware/control/param_table.h"

#include <array>
#include <cstddef>
#include <cstdint>

#include "dbc/dbc.h"
#include "firmware/ports/can_frame.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"

namespace mrm::trace {

// What went wrong with a frame, beyond being well formed on the wire, and its
// text in the decoder's output.
#define MRM_FRAME_ISSUES(C)                                                                     \
  C(kNone, "ok")                                                                                \
  C(kUnknownId, "unknown id")     /* classify() does not know it (or extended/FD/remote) */     \
  C(kWrongLength, "wrong length") /* the codec's exact DLC differs */                           \
  C(kBadCrc, "bad CRC")                                                                         \
  C(kBadField, "bad field")             /* the codec rejected a field (enum range, reserved) */ \
  C(kAliveStale, "alive counter stale") /* counter repeated */                                  \
  C(kAliveLost, "alive counter: frames lost")        /* jumped 2..3 */                          \
  C(kAliveSequence, "alive counter out of sequence") /* jumped further or went back */          \
  C(kDbcMismatch, "DBC disagrees") /* the DBC decodes another value (or lacks it) */            \
  C(kErrorFrame, "error frame")
MRM_PARAM_ENUM(FrameIssue, MRM_FRAME_ISSUES)

struct DecodeStats {
  uint64_t frames = 0;
  uint64_t by_type[8] = {};  // index: MessageType
  uint64_t unknown_id = 0, wrong_length = 0, bad_crc = 0, bad_field = 0;
  uint64_t alive_stale = 0, alive_lost_frames = 0, alive_sequence = 0;
  uint64_t dbc_mismatch = 0, error_frames = 0;
};

struct FrameVerdict {
  FrameKind kind;
  FrameIssue issue = FrameIssue::kNone;  // the first one found; all are counted
  bool dbc_checked = false;
};

class FrameDecoder {
 public:
  // db may be null: no DBC cross-check.
  explicit FrameDecoder(const dbc::Database* db);

  // Decodes f; writes a one-line description (no newline) into text when
  // text != nullptr (cap bytes, always terminated) and updates stats().
  FrameVerdict decode(const CanFrame& f, char* text, size_t cap);
  const DecodeStats& stats() const { return stats_; }

 private:
  class Text;
  // Compares one codec value with the DBC's; notes a mismatch in the text.
  bool agree(const dbc::Message& m, const char* signal, double codec_value, const CanFrame& f,
             Text* t);
  void check_dbc(const CanFrame& f, FrameVerdict* v, Text* t);
  void alive(AliveCounterCheck* check, uint8_t counter, FrameVerdict* v, Text* t);

  const dbc::Database* db_;
  std::array<const dbc::Message*, 0x800> by_id_{};  // 11-bit ids only: the protocol's
  // Per message type and node: the receiver-side alive check (E2E).
  std::array<AliveCounterCheck, 64> alive_sensor_, alive_command_, alive_status_, alive_motor_,
      alive_contact_;
  DecodeStats stats_;
};

}  // namespace mrm::trace
