// SPDX-License-Identifier: Apache-2.0
// The joint on an authenticated CAN FD bus (firmware/auth/session.h): it
// runs on signed frames, and refuses and counts every forged, replayed or
// unsigned one without acting on it; a run of them sends an EMCY; without
// a valid key it never starts.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "arm_config/epoch_file.h"
#include "arm_config/key_file.h"
#include "bench_config/bench_loader.h"
#include "firmware/auth/secoc.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "master/bus_master.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/capture_port.h"
#include "tests/support/shipped_bench.h"

namespace mrm::module {
namespace {

using test::CapturePort;
constexpr BusFormat kFd = BusFormat::kFd;

void fill(uint8_t seed, uint8_t (&k)[auth::kKeyBytes]) {
  for (size_t i = 0; i < auth::kKeyBytes; ++i) k[i] = static_cast<uint8_t>(seed * 31 + i);
}

// The shipped bench's joint 1 on an authenticated FD bus.
class AuthJointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::LoadShippedBench(&bench_));
    cfg_ = test::ShippedJoint1(bench_);
    cfg_.format = kFd;
    cfg_.authenticate = true;
    cfg_.keys_valid = true;
    fill(1, cfg_.keys.master);
    fill(2, cfg_.keys.node);
    uint8_t k[auth::kKeyBytes];
    fill(1, k);
    ASSERT_TRUE(master_.set_key(k));
    fill(2, k);
    ASSERT_TRUE(node_.set_key(k));
    fill(3, k);
    ASSERT_TRUE(attacker_.set_key(k));
  }
  void Make() { m_ = std::make_unique<JointModule>(cfg_, &port_); }

  CanFrame SyncFrame(uint32_t k, uint32_t epoch, const auth::Cmac& key) {
    CanFrame f;
    EXPECT_TRUE(written(encode_sync(SyncMsg{k}, &f, kFd)));
    EXPECT_TRUE(auth::hrt_protect(&f, key, {epoch, k}));
    return f;
  }
  CanFrame NmtFrame(NmtCommand c, const auth::Cmac& key) {
    CanFrame f;
    EXPECT_TRUE(written(encode_nmt(NmtMsg{c, cfg_.node}, &f, kFd)));
    EXPECT_TRUE(auth::hrt_protect(&f, key, {epoch_, ++nmt_seq_}));
    return f;
  }
  CanFrame SensorFrame(uint32_t k, const auth::Cmac& key) {
    // Torque dithers by a count (a live sensor is never frozen).
    const SensorMsg s{0.01, 1e-3 * static_cast<double>(k % 3), cycle_byte(k), alive_.next()};
    CanFrame f;
    EXPECT_TRUE(written(encode_sensor(cfg_.node, s, &f, kFd)));
    EXPECT_TRUE(auth::hrt_protect(&f, key, {epoch_, k}));
    return f;
  }
  void Cycle(const auth::Cmac& sensor_key) {
    ++k_;
    m_->hrt_handle_frame(SyncFrame(k_, epoch_, master_));
    m_->hrt_handle_frame(SensorFrame(k_, sensor_key));
    if (m_->cycle_pending()) m_->hrt_run_cycle();
  }
  void Operational() {
    Make();
    m_->boot();
    Cycle(node_);
    m_->hrt_handle_frame(NmtFrame(NmtCommand::kStart, node_));  // addressed: the node's key
    ASSERT_EQ(m_->nmt_state(), NmtState::kOperational);
    port_.clear();
  }

  sim::BenchConfig bench_;
  JointModuleConfig cfg_;
  CapturePort port_;
  std::unique_ptr<JointModule> m_;
  auth::Cmac master_, node_, attacker_;
  AliveCounter alive_;
  uint32_t k_ = 100, epoch_ = 7, nmt_seq_ = 0;
};

TEST_F(AuthJointTest, RunsOnSignedFramesAndSignsItsCommands) {
  Operational();
  Cycle(node_);
  const auto cmds = port_.of(MessageType::kCommand);
  ASSERT_EQ(cmds.size(), 1u);
  CanFrame plain;
  EXPECT_EQ(auth::hrt_verify(cmds[0], node_, {epoch_, k_}, &plain), auth::AuthResult::kOk);
  EXPECT_EQ(m_->counters().auth_failed, 0u);
  EXPECT_EQ(m_->counters().held_cycles, 0u);
}

TEST_F(AuthJointTest, ForgedNmtIsRefusedAndCounted) {
  Operational();
  // A valid CRC and an unsigned FD frame; a frame signed with another key.
  CanFrame unsigned_stop;
  ASSERT_TRUE(written(encode_nmt(NmtMsg{NmtCommand::kStop, 0}, &unsigned_stop, kFd)));
  m_->hrt_handle_frame(unsigned_stop);
  m_->hrt_handle_frame(NmtFrame(NmtCommand::kStop, attacker_));
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(m_->counters().auth_failed, 2u);
  // A recorded genuine NMT, replayed: its sequence is not above the last.
  const CanFrame stop = NmtFrame(NmtCommand::kEnterPreOperational, node_);
  m_->hrt_handle_frame(NmtFrame(NmtCommand::kStart, node_));
  m_->hrt_handle_frame(stop);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(m_->counters().auth_failed, 3u);
}

TEST_F(AuthJointTest, ReplayedSyncsAreRefused) {
  Operational();
  const CanFrame old = SyncFrame(k_, epoch_, master_);  // this boot, already taken
  const CanFrame earlier_boot = SyncFrame(k_ + 50, epoch_ - 1, master_);
  const uint64_t syncs = m_->counters().syncs;
  m_->hrt_handle_frame(old);
  m_->hrt_handle_frame(earlier_boot);
  m_->hrt_handle_frame(SyncFrame(k_ + 1, epoch_, attacker_));  // forged
  EXPECT_EQ(m_->counters().syncs, syncs);
  EXPECT_EQ(m_->counters().auth_failed, 3u);
  EXPECT_EQ(m_->sync_cycle(), k_);
}

TEST_F(AuthJointTest, ForgedSensorIsNeverTaken) {
  Operational();
  Cycle(attacker_);  // the forged sample is refused: the cycle runs on held data
  EXPECT_EQ(m_->counters().auth_failed, 1u);
  EXPECT_EQ(m_->counters().held_cycles, 1u);
}

TEST_F(AuthJointTest, ARunOfFailuresSendsAnEmcyNotAFault) {
  Operational();
  const uint32_t n = wire::kAuthFailFrames;
  CanFrame forged = NmtFrame(NmtCommand::kStop, attacker_);
  for (uint32_t i = 0; i < n; ++i) m_->hrt_handle_frame(forged);
  const auto emcy = port_.of(MessageType::kEmcy);
  ASSERT_EQ(emcy.size(), 1u);
  CanFrame plain;
  ASSERT_EQ(auth::hrt_verify(emcy[0], node_, {epoch_, k_}, &plain), auth::AuthResult::kOk);
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(plain, cfg_.node, &e, kFd), DecodeResult::kOk);
  EXPECT_EQ(e.fault, FaultCode::kAuthFailures);
  EXPECT_EQ(e.detail, n);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
}

TEST_F(AuthJointTest, WithoutAValidKeyItNeverStarts) {
  cfg_.keys_valid = false;
  Make();
  m_->boot();
  for (int i = 0; i < 5; ++i) Cycle(node_);
  m_->hrt_handle_frame(NmtFrame(NmtCommand::kStart, node_));
  EXPECT_NE(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(m_->counters().syncs, 0u);
  EXPECT_TRUE(port_.of(MessageType::kCommand).empty());
}

TEST_F(AuthJointTest, AKeyOtherThanTheMastersRecordStaysSafe) {
  fill(9, cfg_.keys.node);  // this joint's file differs from the master's record
  Make();
  m_->boot();
  for (int i = 0; i < 5; ++i) Cycle(node_);  // the module signs with the record's key
  m_->hrt_handle_frame(NmtFrame(NmtCommand::kStart, node_));
  EXPECT_NE(m_->nmt_state(), NmtState::kOperational);  // no sample ever verified
  EXPECT_EQ(m_->counters().auth_failed, 6u);           // 5 samples and the NMT start (its key too)
  for (const CanFrame& c : port_.of(MessageType::kCommand)) {
    CanFrame plain;  // and the amplifier refuses what it sends
    EXPECT_EQ(auth::hrt_verify(c, node_, {epoch_, k_}, &plain), auth::AuthResult::kBadMac);
  }
}

// mrm-joint's own key file (arm_config/key_file.h) against the master's
// record: a node key other than the record's leaves the joint safe (never
// operational) and every signed frame it sends refused and counted by the
// master; the file provisioned from the record runs.
TEST_F(AuthJointTest, AJointFileOtherThanTheRecordIsRefusedByTheMaster) {
  std::string dir = testing::TempDir() + "/joint_keys_XXXXXX";
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  arm::KeyRecord record;
  uint8_t k[auth::kKeyBytes];
  for (const int n : {0, 1}) {
    fill(static_cast<uint8_t>(n + 1), k);
    std::copy(std::begin(k), std::end(k), record[n].begin());
  }
  arm::KeyRecord other = record;
  other[1][0] ^= 0x01;  // one bit of the joint's own key
  struct Outcome {
    uint64_t master_refused = 0;
    bool operational = false;
  };
  auto run = [&](const arm::KeyRecord& provisioned) {
    const std::string path = dir + "/joint1.keys";
    std::string error;
    arm::KeyRecord own;
    EXPECT_TRUE(arm::write_joint_key_file(path, provisioned, 1, &error)) << error;
    EXPECT_TRUE(arm::load_key_file(path, &own, &error)) << error;
    EXPECT_TRUE(arm::joint_keys(own, path, 1, &cfg_.keys, &error)) << error;
    master::MasterOptions mo;
    mo.nodes = 1;
    mo.format = kFd;
    mo.authenticate = true;
    mo.epoch = epoch_;
    for (const int n : {0, 1}) std::copy(record[n].begin(), record[n].end(), mo.keys[n]);
    test::CapturePort master_port;
    master::EventRing events;
    master::BusMaster master(mo, &master_port, &events);
    Make();
    m_->boot();
    port_.clear();
    for (int i = 0; i < 20; ++i) {
      ++k_;
      CanFrame sync;
      master.hrt_sync_frame(k_, &sync);
      master.hrt_open_cycle(k_);
      m_->hrt_handle_frame(sync);
      m_->hrt_handle_frame(SensorFrame(k_, node_));  // the amplifier holds the record's key
      if (m_->cycle_pending()) m_->hrt_run_cycle();
      if (i == 2) m_->hrt_handle_frame(NmtFrame(NmtCommand::kStart, node_));
      for (const CanFrame& f : port_.frames) master.hrt_on_frame(f, 0);
      port_.clear();
    }
    return Outcome{master.auth_failures(), m_->nmt_state() == NmtState::kOperational};
  };
  const Outcome right = run(record);
  EXPECT_TRUE(right.operational);
  EXPECT_EQ(right.master_refused, 0u);
  const Outcome wrong = run(other);
  EXPECT_FALSE(wrong.operational);
  EXPECT_GT(wrong.master_refused, 0u);  // its EMCY on the run of refused samples
  EXPECT_GT(m_->counters().auth_failed, 0u);
  std::string error;
  arm::KeyRecord own;
  ASSERT_TRUE(arm::load_key_file(dir + "/joint1.keys", &own, &error));
  EXPECT_FALSE(arm::matches_record(own, "joint1.keys", record, "keys", 1, &error));
  EXPECT_NE(error.find("the key of node 1 differs from the master's record"), std::string::npos)
      << error;
  std::filesystem::remove_all(dir);
}

// Across a master reboot and the joint's own: the master's kept boot count
// gives boot 2 an epoch above boot 1's, the joint keeps the highest it took,
// and the SYNCs recorded in boot 1 (counters far above boot 2's) are refused
// and counted; a joint that kept nothing would take them.
TEST_F(AuthJointTest, AnEarlierBootsFramesAreRefusedAcrossReboots) {
  std::string dir = testing::TempDir() + "/boots_XXXXXX";
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  const std::string master_file = dir + "/keys.epoch", joint_file = dir + "/joint1.keys.epoch";
  std::string note, error;
  uint32_t kept = 0;
  ASSERT_EQ(arm::read_epoch(joint_file, &kept, &error), arm::EpochRead::kMissing);
  cfg_.min_epoch = 0;
  ASSERT_TRUE(arm::next_boot_epoch(master_file, &epoch_, &note, &error)) << error;
  ASSERT_EQ(epoch_, 1u);
  Operational();
  for (int i = 0; i < 5; ++i) Cycle(node_);
  std::vector<CanFrame> boot1;  // what an intruder recorded late in boot 1
  for (uint32_t k = 5000; k < 5020; ++k) boot1.push_back(SyncFrame(k, epoch_, master_));
  ASSERT_TRUE(arm::write_epoch(joint_file, m_->auth_epoch(), &error)) << error;  // its exit

  // The master reboots (boot 2, counters from 1); the joint reboots on its kept epoch.
  ASSERT_TRUE(arm::next_boot_epoch(master_file, &epoch_, &note, &error)) << error;
  ASSERT_EQ(epoch_, 2u);
  ASSERT_EQ(arm::read_epoch(joint_file, &kept, &error), arm::EpochRead::kOk);
  cfg_.min_epoch = kept;
  k_ = 0;
  nmt_seq_ = 0;
  Operational();
  for (int i = 0; i < 5; ++i) Cycle(node_);
  EXPECT_EQ(m_->auth_epoch(), 2u);
  const uint64_t syncs = m_->counters().syncs, failed = m_->counters().auth_failed;
  for (const CanFrame& f : boot1) m_->hrt_handle_frame(f);
  EXPECT_EQ(m_->counters().syncs, syncs);
  EXPECT_EQ(m_->counters().auth_failed, failed + boot1.size());
  EXPECT_EQ(m_->sync_cycle(), k_);
  ASSERT_TRUE(arm::write_epoch(joint_file, m_->auth_epoch(), &error)) << error;

  // The joint reboots again before any SYNC of boot 2: its kept epoch (2)
  // still refuses boot 1's frames.
  ASSERT_EQ(arm::read_epoch(joint_file, &kept, &error), arm::EpochRead::kOk);
  ASSERT_EQ(kept, 2u);
  cfg_.min_epoch = kept;
  Make();
  m_->boot();
  for (const CanFrame& f : boot1) m_->hrt_handle_frame(f);
  EXPECT_EQ(m_->counters().syncs, 0u);
  EXPECT_EQ(m_->counters().auth_failed, boot1.size());

  // The same reboot without the kept epoch takes boot 1's SYNC.
  cfg_.min_epoch = 0;
  Make();
  m_->boot();
  m_->hrt_handle_frame(boot1.back());
  EXPECT_EQ(m_->counters().syncs, 1u);
  EXPECT_EQ(m_->counters().auth_failed, 0u);
  std::filesystem::remove_all(dir);
}

// On an authenticated bus STATUS and heartbeats are unsigned: a replay of
// the joint's own is no twin. A signed EMCY under the node's key, in the
// open cycle, is another node with our id and key: three latch the fault.
TEST_F(AuthJointTest, OnlySignedOwnIdFramesTellOfATwin) {
  Operational();
  for (int i = 0; i < 5; ++i) {
    CanFrame f;
    ASSERT_TRUE(written(encode_heartbeat(cfg_.node, {NmtState::kOperational}, &f, kFd)));
    m_->hrt_handle_frame(f);
    ASSERT_TRUE(written(encode_status(cfg_.node, StatusMsg{}, &f, kFd)));
    m_->hrt_handle_frame(f);
  }
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  for (int i = 0; i < 3; ++i) {
    Cycle(node_);
    EmcyMsg e;
    e.fault = FaultCode::kPositionLimit;
    e.cycle = cycle_byte(k_);
    CanFrame f;
    ASSERT_TRUE(written(encode_emcy(cfg_.node, e, &f, kFd)));
    ASSERT_TRUE(auth::hrt_protect(&f, node_, {epoch_, k_}));
    m_->hrt_handle_frame(f);
  }
  EXPECT_EQ(m_->fault(), FaultCode::kDuplicateNode);
}

}  // namespace
}  // namespace mrm::module
