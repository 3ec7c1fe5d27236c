// SPDX-License-Identifier: Apache-2.0
// Two joint modules with one node id on one bus: each hears the other's
// frames on its own transmit ids (never its own: a CAN controller does not
// receive what it sent) and latches kDuplicateNode within kDuplicateFrames
// cycles, torque off, EMCY 0x8150. A single replayed frame is counted, not a
// fault; a frame that fails its CRC is not counted.
#include <gtest/gtest.h>

#include <random>

#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "tests/support/capture_port.h"
#include "tests/support/shipped_bench.h"

namespace mrm::module {
namespace {

// Two modules, both node 1; frames each sends reach the other only.
class TwoOnOneId : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::BenchConfig bench;
    ASSERT_TRUE(test::LoadShippedBench(&bench));
    cfg_ = test::ShippedJoint1(bench);
    for (int i = 0; i < 2; ++i) joint_[i] = std::make_unique<JointModule>(cfg_, &port_[i]);
  }
  // Delivers what each sent since the last call to the other one.
  void Cross() {
    for (int i = 0; i < 2; ++i) {
      const std::vector<CanFrame> sent = port_[i].frames;
      port_[i].clear();
      for (const CanFrame& f : sent) joint_[1 - i]->hrt_handle_frame(f);
    }
  }
  // One lock-step cycle for both: SYNC, each its sample, run, then the bus.
  void Cycle() {
    ++k_;
    CanFrame sync;
    ASSERT_TRUE(written(encode_sync(SyncMsg{k_}, &sync)));
    SensorMsg s;
    s.position_rad = 0.0;
    s.joint_torque_nm = 1e-3 * static_cast<double>(k_ % 3);
    s.cycle = cycle_byte(k_);
    s.alive = alive_.next();
    CanFrame sensor;
    ASSERT_TRUE(written(encode_sensor(cfg_.node, s, &sensor)));
    for (auto& j : joint_) {
      j->hrt_handle_frame(sync);
      j->hrt_handle_frame(sensor);
      if (j->cycle_pending()) j->hrt_run_cycle();
    }
    Cross();
  }
  JointModuleConfig cfg_;
  test::CapturePort port_[2];
  std::unique_ptr<JointModule> joint_[2];
  AliveCounter alive_;
  uint32_t k_ = 0;
};

TEST_F(TwoOnOneId, BothLatchWithinThreeCyclesTorqueOff) {
  for (auto& j : joint_) j->boot();
  // Boot-up and pre-operational heartbeats: two each, counted, below N.
  Cross();
  for (auto& j : joint_) {
    EXPECT_EQ(j->fault(), FaultCode::kNone);
    EXPECT_EQ(j->counters().foreign_frames, 2u);
  }
  // Every cycle each answers SYNC with a COMMAND (amplifier off before start).
  Cycle();
  for (auto& j : joint_) {
    EXPECT_EQ(j->fault(), FaultCode::kDuplicateNode);
    EXPECT_EQ(j->drive_state(), DriveState::kFault);
  }
  // Started anyway: neither goes operational, neither enables its amplifier.
  CanFrame start;
  ASSERT_TRUE(written(encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &start)));
  for (int i = 0; i < 2; ++i) port_[i].clear();
  for (auto& j : joint_) j->hrt_handle_frame(start);
  // Refused, and the latched fault said again: the master learns why.
  for (int i = 0; i < 2; ++i) {
    const auto emcy = port_[i].of(MessageType::kEmcy);
    ASSERT_EQ(emcy.size(), 1u);
    EmcyMsg e;
    ASSERT_EQ(decode_emcy(emcy[0], cfg_.node, &e), DecodeResult::kOk);
    EXPECT_EQ(e.fault, FaultCode::kDuplicateNode);
    EXPECT_EQ(e.detail, 3u);
  }
  for (int i = 0; i < 2; ++i) port_[i].clear();
  Cycle();
  for (int i = 0; i < 2; ++i) EXPECT_NE(joint_[i]->nmt_state(), NmtState::kOperational);
}

TEST_F(TwoOnOneId, OperationalPairLatchesAndStopsDriving) {
  // The pair meets only once operational (a joint restarted with a wrong id).
  // With the damping fallback, which another fault would answer with torque.
  cfg_.safety.fallback_mode = FallbackMode::kDamping;
  joint_[0] = std::make_unique<JointModule>(cfg_, &port_[0]);
  JointModule& a = *joint_[0];
  a.boot();
  port_[0].clear();
  for (int c = 0; c < 3; ++c) {
    ++k_;
    CanFrame sync, sensor;
    ASSERT_TRUE(written(encode_sync(SyncMsg{k_}, &sync)));
    SensorMsg s;
    s.cycle = cycle_byte(k_);
    s.alive = alive_.next();
    s.joint_torque_nm = 1e-3 * static_cast<double>(k_ % 3);
    ASSERT_TRUE(written(encode_sensor(cfg_.node, s, &sensor)));
    a.hrt_handle_frame(sync);
    a.hrt_handle_frame(sensor);
    if (c == 0) {
      CanFrame start;
      ASSERT_TRUE(written(encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &start)));
      a.hrt_handle_frame(start);
    }
    a.hrt_run_cycle();
  }
  ASSERT_EQ(a.nmt_state(), NmtState::kOperational);
  port_[0].clear();
  // The other node's COMMAND frames, valid, one a cycle.
  AliveCounter other;
  int cycles = 0;
  while (a.fault() == FaultCode::kNone && cycles < 10) {
    ++cycles;
    CommandMsg m;
    m.motor_torque_nm = 0.01;
    m.cycle = cycle_byte(k_);
    m.alive = other.next();
    m.torque_enable = true;
    CanFrame f;
    ASSERT_TRUE(written(encode_command(cfg_.node, m, &f)));
    a.hrt_handle_frame(f);
  }
  EXPECT_EQ(cycles, 3);
  EXPECT_EQ(a.fault(), FaultCode::kDuplicateNode);
  const auto emcy = port_[0].of(MessageType::kEmcy);
  ASSERT_EQ(emcy.size(), 1u);
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(emcy[0], cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.error_code, 0x8150);
  EXPECT_EQ(e.fault, FaultCode::kDuplicateNode);
  EXPECT_EQ(e.detail, 3u);
  // Its next cycle's command, on a fresh sample of a moving joint: amplifier
  // off all the same (two controllers on one motor: neither may drive it).
  ++k_;
  CanFrame sync, sensor;
  ASSERT_TRUE(written(encode_sync(SyncMsg{k_}, &sync)));
  SensorMsg s;
  s.position_rad = 0.01;
  s.cycle = cycle_byte(k_);
  s.alive = alive_.next();
  ASSERT_TRUE(written(encode_sensor(cfg_.node, s, &sensor)));
  a.hrt_handle_frame(sync);
  a.hrt_handle_frame(sensor);
  a.hrt_run_cycle();
  const auto cmds = port_[0].of(MessageType::kCommand);
  ASSERT_FALSE(cmds.empty());
  CommandMsg c;
  ASSERT_EQ(decode_command(cmds.back(), cfg_.node, &c), DecodeResult::kOk);
  EXPECT_FALSE(c.torque_enable);
  EXPECT_EQ(c.motor_torque_nm, 0.0);
}

TEST_F(TwoOnOneId, AReplayIsCountedABadCrcIsNotAndOldOnesAreForgotten) {
  JointModule& a = *joint_[0];
  a.boot();
  CommandMsg m;
  m.alive = 1;
  CanFrame f;
  ASSERT_TRUE(written(encode_command(cfg_.node, m, &f)));
  CanFrame bad = f;
  bad.data[4] ^= 0x5A;  // the CRC byte
  for (int i = 0; i < 5; ++i) a.hrt_handle_frame(bad);
  EXPECT_EQ(a.counters().foreign_frames, 0u);
  // Two replays, then a third more than 100 cycles later: three, no fault.
  a.hrt_handle_frame(f);
  a.hrt_handle_frame(f);
  for (int c = 0; c < 102; ++c) {
    CanFrame sync;
    ASSERT_TRUE(written(encode_sync(SyncMsg{++k_}, &sync)));
    a.hrt_handle_frame(sync);
  }
  a.hrt_handle_frame(f);
  EXPECT_EQ(a.counters().foreign_frames, 3u);
  EXPECT_EQ(a.fault(), FaultCode::kNone);
}

// A babbler on the joint's COMMAND id (cangen's random payloads, 5 bytes, as
// tools/fault-matrix's babble rows send) through a long boot: about one frame
// in a thousand passes the CRC and the field checks by chance, so before the
// first SYNC (the joint's cycle does not move) they added up to a duplicate
// node and the joint never started. A twin answers the SYNC the joint has
// open: a COMMAND of another cycle is a babbler's or a replay, counted only.
TEST_F(TwoOnOneId, ABabblersValidByChanceCommandsAreNoTwin) {
  JointModule& a = *joint_[0];
  a.boot();
  std::mt19937 rng(7);
  auto babble = [&](int frames) {
    int valid = 0;
    for (int i = 0; i < frames; ++i) {
      CanFrame f;
      f.id = 0x200 + cfg_.node;
      f.len = 5;
      for (int b = 0; b < 5; ++b) f.data[b] = static_cast<uint8_t>(rng());
      CommandMsg m;
      if (decode_command(f, cfg_.node, &m) == DecodeResult::kOk) ++valid;
      a.hrt_handle_frame(f);
    }
    return valid;
  };
  // 20 s of boot at cangen's 5 ms: the frames a loaded host's boot sees.
  const int before_sync = babble(4000);
  EXPECT_GE(before_sync, 3);  // enough to have latched before
  EXPECT_EQ(a.counters().foreign_frames, static_cast<uint64_t>(before_sync));
  EXPECT_EQ(a.fault(), FaultCode::kNone);
  // And while SYNCs run, one burst of them between two SYNCs.
  CanFrame sync;
  ASSERT_TRUE(written(encode_sync(SyncMsg{++k_}, &sync)));
  a.hrt_handle_frame(sync);
  EXPECT_GE(babble(12000), 3);
  EXPECT_EQ(a.fault(), FaultCode::kNone);
}

// A twin's COMMAND answers the SYNC the joint has open or, late, the one
// before; one of two cycles back is no evidence, and neither is a COMMAND
// before the first SYNC (the joint's cycle 0 is no cycle of the master's).
TEST_F(TwoOnOneId, OnlyACommandOfTheOpenCycleOrTheOneBeforeIsATwin) {
  JointModule& a = *joint_[0];
  a.boot();
  auto command = [&](uint32_t cycle) {
    CommandMsg m;
    m.cycle = cycle_byte(cycle);
    CanFrame f;
    ASSERT_TRUE(written(encode_command(cfg_.node, m, &f)));
    a.hrt_handle_frame(f);
  };
  for (int i = 0; i < 3; ++i) {
    command(0);
    command(255);
  }
  EXPECT_EQ(a.counters().foreign_frames, 6u);
  EXPECT_EQ(a.fault(), FaultCode::kNone);
  CanFrame sync;
  ASSERT_TRUE(written(encode_sync(SyncMsg{k_ = 40}, &sync)));
  a.hrt_handle_frame(sync);
  for (int i = 0; i < 3; ++i) command(k_ - 2);
  EXPECT_EQ(a.counters().foreign_frames, 9u);
  EXPECT_EQ(a.fault(), FaultCode::kNone);
  for (int i = 0; i < 3; ++i) command(k_ - 1);
  EXPECT_EQ(a.fault(), FaultCode::kDuplicateNode);
}

}  // namespace
}  // namespace mrm::module
