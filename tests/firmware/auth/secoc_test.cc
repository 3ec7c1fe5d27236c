// SPDX-License-Identifier: Apache-2.0
// The authenticated layouts of the wire table: a protected frame verifies
// under its key and freshness and under nothing else, and decodes as the FD
// frame it was.
#include <gtest/gtest.h>

#include "firmware/auth/secoc.h"
#include "firmware/protocol/codec.h"

namespace {

using namespace mrm;
using auth::AuthResult;
using auth::Freshness;

constexpr BusFormat kFd = BusFormat::kFd;

void key_of(uint8_t seed, auth::Cmac* c) {
  uint8_t k[auth::kKeyBytes];
  for (size_t i = 0; i < sizeof k; ++i) k[i] = static_cast<uint8_t>(seed + 17 * i);
  ASSERT_TRUE(c->set_key(k));
}

CanFrame command_frame() {
  CommandMsg m;
  m.motor_torque_nm = 0.25;
  m.cycle = 7;
  m.alive = 3;
  m.torque_enable = true;
  CanFrame f;
  EXPECT_TRUE(written(encode_command(2, m, &f, kFd)));
  return f;
}

TEST(Secoc, CommandRoundTrip) {
  auth::Cmac key;
  key_of(1, &key);
  CanFrame f = command_frame();
  const Freshness fv{5, 0x107};
  ASSERT_TRUE(auth::hrt_protect(&f, key, fv));
  constexpr uint8_t kAuthDlc = wire::message("COMMAND").auth_dlc;
  EXPECT_EQ(f.len, kAuthDlc);
  CanFrame plain;
  ASSERT_EQ(auth::hrt_verify(f, key, fv, &plain), AuthResult::kOk);
  CommandMsg out;
  ASSERT_EQ(decode_command(plain, 2, &out, kFd), DecodeResult::kOk);
  EXPECT_EQ(out.cycle, 7);
  EXPECT_TRUE(out.torque_enable);
}

TEST(Secoc, RefusesAnyChange) {
  auth::Cmac key, other;
  key_of(1, &key);
  key_of(2, &other);
  CanFrame f = command_frame();
  const Freshness fv{5, 0x107};
  ASSERT_TRUE(auth::hrt_protect(&f, key, fv));
  CanFrame plain;
  // Another key, another epoch, another cycle of the same low byte (a replay
  // 256 cycles later), every single bit flipped, another id: all refused.
  EXPECT_EQ(auth::hrt_verify(f, other, fv, &plain), AuthResult::kBadMac);
  EXPECT_EQ(auth::hrt_verify(f, key, {6, 0x107}, &plain), AuthResult::kBadMac);
  EXPECT_EQ(auth::hrt_verify(f, key, {5, 0x207}, &plain), AuthResult::kBadMac);
  for (int bit = 0; bit < 8 * f.len; ++bit) {
    CanFrame g = f;
    g.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_EQ(auth::hrt_verify(g, key, fv, &plain), AuthResult::kBadMac) << "bit " << bit;
  }
  CanFrame g = f;
  g.id = command_id(3);
  EXPECT_EQ(auth::hrt_verify(g, key, fv, &plain), AuthResult::kBadMac);
  g = f;
  g.len = wire::kCommandFdDlc;  // the unauthenticated FD frame
  EXPECT_EQ(auth::hrt_verify(g, key, fv, &plain), AuthResult::kWrongLength);
  auth::Cmac none;
  EXPECT_EQ(auth::hrt_verify(f, none, fv, &plain), AuthResult::kBadMac);
}

TEST(Secoc, SyncAndNmtCarryTheirFreshness) {
  auth::Cmac key;
  key_of(9, &key);
  CanFrame s;
  ASSERT_TRUE(written(encode_sync({0x01020304}, &s, kFd)));
  ASSERT_TRUE(auth::hrt_protect(&s, key, {42, 0x01020304}));
  constexpr uint8_t kSyncAuthDlc = wire::message("SYNC").auth_dlc;
  EXPECT_EQ(s.len, kSyncAuthDlc);
  Freshness fv;
  ASSERT_TRUE(auth::carried_freshness(s, &fv));
  EXPECT_EQ(fv.epoch, 42u);
  EXPECT_EQ(fv.counter, 0x01020304u);
  CanFrame plain;
  ASSERT_EQ(auth::hrt_verify(s, key, fv, &plain), AuthResult::kOk);
  SyncMsg sm;
  ASSERT_EQ(decode_sync(plain, &sm, kFd), DecodeResult::kOk);
  EXPECT_EQ(sm.counter, 0x01020304u);

  CanFrame n;
  ASSERT_TRUE(written(encode_nmt({NmtCommand::kStop, 0}, &n, kFd)));
  ASSERT_TRUE(auth::hrt_protect(&n, key, {42, 9}));
  ASSERT_TRUE(auth::carried_freshness(n, &fv));
  EXPECT_EQ(fv.epoch, 42u);
  EXPECT_EQ(fv.counter, 9u);
  EXPECT_EQ(auth::hrt_verify(n, key, fv, &plain), AuthResult::kOk);
  // A forger who rewrites the carried sequence breaks the tag.
  constexpr uint8_t kSeqByte = wire::auth_signal("NMT", "Sequence").start_bit / 8;
  n.data[kSeqByte] ^= 1;
  ASSERT_TRUE(auth::carried_freshness(n, &fv));
  EXPECT_EQ(auth::hrt_verify(n, key, fv, &plain), AuthResult::kBadMac);
}

TEST(Secoc, OnlyTheTablesFramesAreProtected) {
  auth::Cmac key;
  key_of(3, &key);
  StatusMsg st;
  CanFrame f;
  ASSERT_TRUE(written(encode_status(1, st, &f, kFd)));
  EXPECT_FALSE(auth::hrt_protect(&f, key, {}));
  CanFrame plain;
  EXPECT_EQ(auth::hrt_verify(f, key, {}, &plain), AuthResult::kNotProtected);
  EXPECT_EQ(auth::auth_layout(heartbeat_id(1)), nullptr);
  EXPECT_EQ(auth::auth_layout(motor_id(1)), nullptr);
  static_assert(wire::message("NMT").auth_dlc && wire::message("SYNC").auth_dlc &&
                wire::message("SENSOR").auth_dlc && wire::message("COMMAND").auth_dlc &&
                wire::message("EMCY").auth_dlc && !wire::message("STATUS").auth_dlc);
  EXPECT_EQ(auth::auth_layout(emcy_id(4))->name, std::string("EMCY"));
  EXPECT_EQ(auth::auth_layout(wire::kSyncId)->name, std::string("SYNC"));
}

TEST(Secoc, CycleByteToCounter) {
  EXPECT_EQ(auth::counter_for_cycle_byte(0x1234, 0x34), 0x1234u);
  EXPECT_EQ(auth::counter_for_cycle_byte(0x1234, 0x30), 0x1230u);
  EXPECT_EQ(auth::counter_for_cycle_byte(0x1234, 0x40), 0x1140u);
}

}  // namespace
