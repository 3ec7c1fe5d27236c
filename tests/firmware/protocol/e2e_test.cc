// SPDX-License-Identifier: Apache-2.0
// CRC-8H2F and alive counter supervision.
#include "firmware/protocol/e2e.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace mrm {
namespace {

uint8_t crc_of(std::vector<uint8_t> v) { return crc8h2f(v.data(), v.size()); }

// Bit-by-bit reference, independent of the table.
uint8_t crc_reference(const uint8_t* d, size_t n) {
  uint8_t crc = 0xFF;
  for (size_t i = 0; i < n; ++i) {
    crc ^= d[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 0x80) ? uint8_t((crc << 1) ^ 0x2F) : uint8_t(crc << 1);
  }
  return crc ^ 0xFF;
}

TEST(Crc8H2F, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc8h2f(reinterpret_cast<const uint8_t*>(s), std::strlen(s)), 0xDF);
}

// Test vectors of the AUTOSAR CRC library specification (SWS_Crc, CRC8H2F).
TEST(Crc8H2F, AutosarVectors) {
  EXPECT_EQ(crc_of({0x00, 0x00, 0x00, 0x00}), 0x12);
  EXPECT_EQ(crc_of({0xF2, 0x01, 0x83}), 0xC2);
  EXPECT_EQ(crc_of({0x0F, 0xAA, 0x00, 0x55}), 0xC6);
  EXPECT_EQ(crc_of({0x00, 0xFF, 0x55, 0x11}), 0x77);
  EXPECT_EQ(crc_of({0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}), 0x11);
  EXPECT_EQ(crc_of({0x92, 0x6B, 0x55}), 0x33);
  EXPECT_EQ(crc_of({0xFF, 0xFF, 0xFF, 0xFF}), 0x6C);
}

TEST(Crc8H2F, TableMatchesBitwiseReference) {
  uint8_t buf[9];
  for (int a = 0; a < 256; ++a) {
    for (int i = 0; i < 9; ++i) buf[i] = static_cast<uint8_t>(a * 31 + i * 97);
    for (size_t n = 0; n <= sizeof(buf); ++n) ASSERT_EQ(crc8h2f(buf, n), crc_reference(buf, n));
  }
}

TEST(E2eCrc, IsCrcOverIdLittleEndianThenPayload) {
  const uint8_t payload[] = {1, 2, 3, 4, 5, 6, 7};
  const uint8_t joined[] = {0x81, 0x01, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(e2e_crc(0x181, payload, sizeof(payload)), crc8h2f(joined, sizeof(joined)));
  EXPECT_NE(e2e_crc(0x181, payload, sizeof(payload)), e2e_crc(0x182, payload, sizeof(payload)));
}

TEST(AliveCounter, SenderWraps) {
  AliveCounter c;
  for (int i = 0; i < 40; ++i) EXPECT_EQ(c.next(), i % 16);
  c.reset();
  EXPECT_EQ(c.next(), 0);
}

TEST(AliveCounterCheck, FirstThenInSequenceIncludingWrap) {
  AliveCounterCheck chk;
  EXPECT_FALSE(chk.synced());
  EXPECT_EQ(chk.check(13), AliveResult::kFirst);
  EXPECT_TRUE(chk.synced());
  EXPECT_EQ(chk.check(14), AliveResult::kOk);
  EXPECT_EQ(chk.check(15), AliveResult::kOk);
  EXPECT_EQ(chk.check(0), AliveResult::kOk);  // 15 -> 0
  for (int i = 1; i < 50; ++i) EXPECT_EQ(chk.check(static_cast<uint8_t>(i % 16)), AliveResult::kOk);
}

TEST(AliveCounterCheck, RepeatedIsStaleAndKeepsReference) {
  AliveCounterCheck chk;
  chk.check(4);
  EXPECT_EQ(chk.check(4), AliveResult::kRepeated);
  EXPECT_EQ(chk.check(4), AliveResult::kRepeated);
  EXPECT_EQ(chk.check(5), AliveResult::kOk);
}

TEST(AliveCounterCheck, LossWithinMaxDeltaIsAccepted) {
  AliveCounterCheck chk;  // default max_delta 3
  EXPECT_EQ(chk.max_delta(), AliveCounterCheck::kDefaultMaxDelta);
  chk.check(0);
  EXPECT_EQ(chk.check(2), AliveResult::kOkLost);
  EXPECT_EQ(chk.lost(), 1);
  EXPECT_EQ(chk.check(5), AliveResult::kOkLost);
  EXPECT_EQ(chk.lost(), 2);
  EXPECT_EQ(chk.check(6), AliveResult::kOk);
  EXPECT_EQ(chk.lost(), 0);
  EXPECT_EQ(chk.check(14), AliveResult::kWrongSequence);  // candidate for a new sequence
  EXPECT_EQ(chk.check(15), AliveResult::kOk);             // follows it: re-anchored on 15
  EXPECT_EQ(chk.check(2), AliveResult::kOkLost);          // 15 -> 2 across the wrap: delta 3
  EXPECT_EQ(chk.lost(), 2);
}

TEST(AliveCounterCheck, AStrayFrameCostsNoGenuineOne) {
  AliveCounterCheck chk;
  chk.check(5);
  EXPECT_EQ(chk.check(6), AliveResult::kOk);
  // A replayed old frame (or an injected one) is rejected ...
  EXPECT_EQ(chk.check(1), AliveResult::kWrongSequence);
  // ... and the sender's next genuine frame is still accepted.
  EXPECT_EQ(chk.check(7), AliveResult::kOk);
  EXPECT_EQ(chk.check(8), AliveResult::kOk);
}

TEST(AliveCounterCheck, TooLargeJumpOrBackwardsIsWrongSequenceThenResyncs) {
  AliveCounterCheck chk;
  chk.check(0);
  EXPECT_EQ(chk.check(4), AliveResult::kWrongSequence);  // delta 4 > 3
  EXPECT_EQ(chk.check(5), AliveResult::kOk);             // re-anchored on 4
  EXPECT_EQ(chk.check(4), AliveResult::kWrongSequence);  // backwards (delta 15)
  // A sender that restarted at 0 is accepted from its second frame on.
  EXPECT_EQ(chk.check(0), AliveResult::kWrongSequence);
  EXPECT_EQ(chk.check(1), AliveResult::kOk);
}

TEST(AliveCounterCheck, StrictMaxDeltaOne) {
  AliveCounterCheck chk(1);
  chk.check(7);
  EXPECT_EQ(chk.check(9), AliveResult::kWrongSequence);
  EXPECT_EQ(chk.check(10), AliveResult::kOk);
}

TEST(AliveCounterCheck, MaxDeltaClamped) {
  EXPECT_EQ(AliveCounterCheck(0).max_delta(), 1);
  EXPECT_EQ(AliveCounterCheck(20).max_delta(), AliveCounterCheck::kMaxMaxDelta);
  AliveCounterCheck chk(7);
  chk.check(0);
  EXPECT_EQ(chk.check(7), AliveResult::kOkLost);
  EXPECT_EQ(chk.check(15), AliveResult::kWrongSequence);  // delta 8: ambiguous, rejected
}

TEST(AliveCounterCheck, InvalidCounterLeavesStateAlone) {
  AliveCounterCheck chk;
  EXPECT_EQ(chk.check(16), AliveResult::kInvalid);
  EXPECT_FALSE(chk.synced());
  chk.check(3);
  EXPECT_EQ(chk.check(0xFF), AliveResult::kInvalid);
  EXPECT_EQ(chk.check(4), AliveResult::kOk);
}

TEST(AliveCounterCheck, ResetResynchronises) {
  AliveCounterCheck chk;
  chk.check(9);
  chk.reset();
  EXPECT_FALSE(chk.synced());
  EXPECT_EQ(chk.check(0), AliveResult::kFirst);
  EXPECT_EQ(chk.check(1), AliveResult::kOk);
}

TEST(AliveCounterCheck, NamesAreDistinct) {
  EXPECT_STREQ(to_string(AliveResult::kOkLost), "ok_lost");
  EXPECT_STREQ(to_string(AliveResult::kRepeated), "repeated");
  EXPECT_STREQ(to_string(static_cast<AliveResult>(77)), "unknown");
}

}  // namespace
}  // namespace mrm
