// SPDX-License-Identifier: Apache-2.0
// The control-path API is noexcept and never touches the heap. This binary
// links the allocation interposer (tests/support/alloc_interposer.h) and
// counts every allocator and operator new/delete call around the calls.
#include <gtest/gtest.h>

#include <limits>
#include <new>
#include <type_traits>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/quantize.h"
#include "tests/support/alloc_interposer.h"

namespace mrm {
namespace {

CanFrame f;
const CanFrame cf{};
SensorMsg sm;
CommandMsg cm;
StatusMsg st;
EmcyMsg em;
HeartbeatMsg hb;
NmtMsg nm;
SyncMsg sy;
AliveCounterCheck chk;
const uint8_t bytes[8] = {};

static_assert(noexcept(encode_nmt(nm, &f)) && noexcept(decode_nmt(cf, &nm)));
static_assert(noexcept(encode_sync(sy, &f)) && noexcept(decode_sync(cf, &sy)));
static_assert(noexcept(encode_sensor(1, sm, &f)) && noexcept(decode_sensor(cf, 1, &sm)));
static_assert(noexcept(encode_command(1, cm, &f)) && noexcept(decode_command(cf, 1, &cm)));
static_assert(noexcept(encode_status(1, st, &f)) && noexcept(decode_status(cf, 1, &st)));
static_assert(noexcept(encode_emcy(1, em, &f)) && noexcept(decode_emcy(cf, 1, &em)));
static_assert(noexcept(encode_heartbeat(1, hb, &f)) && noexcept(decode_heartbeat(cf, 1, &hb)));
static_assert(noexcept(classify(0u)) && noexcept(to_string(DecodeResult::kOk)));
static_assert(noexcept(crc8h2f(bytes, 8)) && noexcept(e2e_crc(0u, bytes, 8)));
static_assert(noexcept(chk.check(0)) && noexcept(chk.reset()));
static_assert(noexcept(quantize_position(0.0)) && noexcept(position_to_counts(0.0)) && noexcept(
    counts_to_position(0)));
static_assert(noexcept(emcy_code_for(FaultCode::kNone)) && noexcept(to_string(FaultCode::kNone)));
// Plain data, fixed size: can live in static storage on an MCU.
static_assert(std::is_trivially_copyable_v<SensorMsg> && std::is_trivially_copyable_v<StatusMsg>);
static_assert(std::is_trivially_copyable_v<AliveCounterCheck>);
static_assert(std::is_trivially_destructible_v<AliveCounterCheck>);

// The interposer is linked and counts: a deliberate allocation is seen.
TEST(AllocationFree, InterposerCountsADeliberateNew) {
  const test::AllocCounts n = test::CountADeliberateNew();
  EXPECT_EQ(n.new_delete, 2);  // new + delete
}

TEST(AllocationFree, EncodeDecodeOfEveryFrame) {
  int ok = 0;
  test::AllocCounts n;
  {
    test::AllocScope armed;
    for (int i = 0; i < 1000; ++i) {
      const uint8_t node = static_cast<uint8_t>(1 + i % 63);
      sm.position_rad = i * 0.01;
      sm.alive = static_cast<uint8_t>(i % 16);
      ok +=
          written(encode_sensor(node, sm, &f)) && decode_sensor(f, node, &sm) == DecodeResult::kOk;
      ok += written(encode_command(node, cm, &f)) &&
            decode_command(f, node, &cm) == DecodeResult::kOk;
      st.page = (i & 1) ? StatusPage::kTiming : StatusPage::kDrive;
      ok +=
          written(encode_status(node, st, &f)) && decode_status(f, node, &st) == DecodeResult::kOk;
      ok += written(encode_emcy(node, em, &f)) && decode_emcy(f, node, &em) == DecodeResult::kOk;
      ok += written(encode_heartbeat(node, hb, &f)) &&
            decode_heartbeat(f, node, &hb) == DecodeResult::kOk;
      ok += written(encode_nmt(nm, &f)) && decode_nmt(f, &nm) == DecodeResult::kOk;
      sy.counter = 0xFFFFFF00u + static_cast<uint32_t>(i);  // crosses the 2^32 wrap
      ok += written(encode_sync(sy, &f)) && decode_sync(f, &sy) == DecodeResult::kOk;
      ok += chk.check(static_cast<uint8_t>(i % 16)) != AliveResult::kInvalid;
      sm.position_rad =
          (i & 1 ? 1 : -1) * std::numeric_limits<double>::infinity();  // rejection path
      ok += encode_sensor(node, sm, &f) == EncodeResult::kNotFinite;
    }
    armed.Disarm();
    n = armed.counts();
  }
  EXPECT_EQ(ok, 9000);
  EXPECT_EQ(n.new_delete, 0);
  EXPECT_EQ(n.c_alloc, 0);
}

}  // namespace
}  // namespace mrm
