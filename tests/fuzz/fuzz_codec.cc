// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: one CAN frame (and a run of alive counters) through the
// wire codec and the E2E checks. Beyond "no crash, no UB", it asserts what
// codec.h promises:
//  - decoding reads no byte at or beyond len: the same frame with other bytes
//    past len decodes to the same result;
//  - a frame that decodes kOk re-encodes to the same bytes (lossless
//    quantisation on the wire grid), for SENSOR and COMMAND;
//  - the CRC can be computed in pieces.
// Input: [id lo, id hi, flags, len, node, payload (64), alive counters...].
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/wire_format.h"

namespace {

using namespace mrm;

struct Decoded {
  DecodeResult nmt, sync, sensor, command, status, emcy, heartbeat;
  bool operator==(const Decoded& o) const { return std::memcmp(this, &o, sizeof o) == 0; }
};

Decoded DecodeAll(const CanFrame& f, uint8_t node) {
  NmtMsg nmt;
  SyncMsg sync;
  SensorMsg sensor;
  CommandMsg command;
  StatusMsg status;
  EmcyMsg emcy;
  HeartbeatMsg hb;
  return {decode_nmt(f, &nmt),
          decode_sync(f, &sync),
          decode_sensor(f, node, &sensor),
          decode_command(f, node, &command),
          decode_status(f, node, &status),
          decode_emcy(f, node, &emcy),
          decode_heartbeat(f, node, &hb)};
}

// A broken promise: name it, then abort (libFuzzer keeps the input).
#define CHECK(cond)                                                  \
  do {                                                               \
    if (!(cond)) {                                                   \
      std::fprintf(stderr, "fuzz_codec: check failed: %s\n", #cond); \
      std::abort();                                                  \
    }                                                                \
  } while (0)

// Same bytes on the wire (id, flags, len, payload up to len).
bool SameFrame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.flags == b.flags && a.len == b.len &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 5) return 0;
  CanFrame f;
  f.id = (data[0] | (data[1] << 8)) & 0x7FF;
  f.flags = data[2] & 0x1F;
  // A classic frame has no bit-rate-switch bit on the wire (hal never sets it).
  if (!(f.flags & CanFrame::kFlagFd)) f.flags &= ~CanFrame::kFlagBrs;
  if (f.flags & CanFrame::kFlagExtended) f.id |= static_cast<uint32_t>(data[0]) << 21;
  f.len = data[3] % 65;
  const uint8_t node = data[4];
  data += 5;
  size -= 5;
  const size_t n = size < 64 ? size : 64;
  std::memcpy(f.data, data, n);
  data += n;
  size -= n;

  const FrameKind kind = classify(f.id);
  const uint8_t own = kind.node != 0 ? kind.node : node;
  const Decoded d = DecodeAll(f, own);
  // Bytes past len must not matter.
  CanFrame g = f;
  for (size_t i = g.len; i < sizeof g.data; ++i) g.data[i] = static_cast<uint8_t>(~g.data[i]);
  CHECK(DecodeAll(g, own) == d);

  SensorMsg s;
  if (decode_sensor(f, own, &s) == DecodeResult::kOk) {
    CanFrame again;
    CHECK(written(encode_sensor(own, s, &again)));
    CHECK(SameFrame(f, again));
  }
  CommandMsg c;
  if (decode_command(f, own, &c) == DecodeResult::kOk) {
    CanFrame again;
    CHECK(written(encode_command(own, c, &again)));
    CHECK(SameFrame(f, again));
  }

  const size_t cut = f.len / 2;
  const uint8_t pieces =
      crc8h2f_update(crc8h2f_update(wire::kCrcInit, f.data, cut), f.data + cut, f.len - cut);
  CHECK(crc8h2f(f.data, f.len) == static_cast<uint8_t>(pieces ^ wire::kCrcXorOut));
  (void)e2e_crc(f.id, f.data, f.len);

  // The rest: a stream of alive counters into one checker.
  AliveCounterCheck check(node & 7);
  for (size_t i = 0; i < size; ++i) {
    const AliveResult r = check.check(data[i]);
    CHECK((r == AliveResult::kInvalid) == (data[i] > 15));
  }
  return 0;
}
