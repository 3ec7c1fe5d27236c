// SPDX-License-Identifier: Apache-2.0
// The joint module's state machine and supervision, in process, against a
// capture port: boot, NMT, sensor supervision (missing / invalid for N
// cycles), EMCY content, latching and reset, NaN handling, limits reported
// apart from faults, and the damping fallback with its torque cap.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/capture_port.h"
#include "tests/support/shipped_bench.h"

namespace mrm::module {
namespace {

using test::CapturePort;

JointModuleConfig BenchJoint1() {
  sim::BenchConfig bench;
  EXPECT_TRUE(test::LoadShippedBench(&bench));
  return test::ShippedJoint1(bench);
}

class JointModuleTest : public ::testing::Test {
 protected:
  void Make(const JointModuleConfig& cfg) {
    cfg_ = cfg;
    m_ = std::make_unique<JointModule>(cfg_, &port_);
  }
  void SetUp() override { Make(BenchJoint1()); }

  void Sync(uint32_t k) {
    CanFrame f;
    ASSERT_TRUE(written(encode_sync(SyncMsg{k}, &f)));
    m_->hrt_handle_frame(f);
    k_ = k;
  }
  CanFrame SensorFrame(uint32_t k, double q, bool corrupt = false) {
    SensorMsg s;
    s.position_rad = q;
    // A live torque sensor is never bit-identical for long (its noise):
    // a count of dither, unless a test freezes it.
    s.joint_torque_nm =
        frozen_torque_ ? *frozen_torque_ : contact_nm_ + 1e-3 * static_cast<double>(k % 3);
    s.cycle = cycle_byte(k);
    s.alive = alive_.next();
    CanFrame f;
    EXPECT_TRUE(written(encode_sensor(cfg_.node, s, &f)));
    if (corrupt) f.data[7] ^= 0x5A;
    return f;
  }
  // One lock-step cycle: SYNC, the sample (unless missing), run.
  void Cycle(double q, bool sample = true, bool corrupt = false) {
    Sync(k_ + 1);
    if (sample) m_->hrt_handle_frame(SensorFrame(k_, q, corrupt));
    ASSERT_TRUE(m_->cycle_pending());
    m_->hrt_run_cycle();
  }
  void Nmt(NmtCommand c) {
    CanFrame f;
    ASSERT_TRUE(written(encode_nmt(NmtMsg{c, cfg_.node}, &f)));
    m_->hrt_handle_frame(f);
  }
  void Operational(double q = 0.0) {
    m_->boot();
    Cycle(q);
    Nmt(NmtCommand::kStart);
    ASSERT_EQ(m_->nmt_state(), NmtState::kOperational);
    port_.clear();
  }
  // One cycle whose sample carries the sensor board's fault flags.
  void FlaggedCycle(bool encoder_fault, bool torque_sensor_fault) {
    SensorMsg bad;
    bad.cycle = cycle_byte(k_ + 1);
    bad.alive = alive_.next();
    bad.encoder_fault = encoder_fault;
    bad.torque_sensor_fault = torque_sensor_fault;
    CanFrame f;
    ASSERT_TRUE(written(encode_sensor(cfg_.node, bad, &f)));
    Sync(k_ + 1);
    m_->hrt_handle_frame(f);
    m_->hrt_run_cycle();
  }
  // A joint of `cfg` booted at angle q and told to enter identification.
  void Identify(const JointModuleConfig& cfg, double q) {
    Make(cfg);
    m_->boot();
    Cycle(q);
    Nmt(NmtCommand::kEnterIdentification);
  }
  CommandMsg LastCommand() {
    const auto cmds = port_.of(MessageType::kCommand);
    EXPECT_FALSE(cmds.empty());
    CommandMsg c;
    if (!cmds.empty()) {
      EXPECT_EQ(decode_command(cmds.back(), cfg_.node, &c), DecodeResult::kOk);
    }
    return c;
  }
  std::vector<EmcyMsg> Emcys() {
    std::vector<EmcyMsg> out;
    for (const CanFrame& f : port_.of(MessageType::kEmcy)) {
      EmcyMsg e;
      EXPECT_EQ(decode_emcy(f, cfg_.node, &e), DecodeResult::kOk);
      out.push_back(e);
    }
    return out;
  }
  size_t Commands() const { return port_.of(MessageType::kCommand).size(); }
  std::vector<NmtState> Heartbeats() {
    std::vector<NmtState> out;
    for (const CanFrame& f : port_.of(MessageType::kHeartbeat)) {
      HeartbeatMsg h;
      EXPECT_EQ(decode_heartbeat(f, cfg_.node, &h), DecodeResult::kOk);
      out.push_back(h.state);
    }
    return out;
  }

  JointModuleConfig cfg_;
  CapturePort port_;
  std::unique_ptr<JointModule> m_;
  AliveCounter alive_;
  uint32_t k_ = 99;
  const double* frozen_torque_ = nullptr;  // the torque every frame carries (a frozen sensor)
  double contact_nm_ = 0.0;                // a touch on the link, on top of the dither
};

TEST_F(JointModuleTest, BootSendsBootUpThenPreOperationalHeartbeat) {
  m_->boot();
  EXPECT_EQ(Heartbeats(), (std::vector<NmtState>{NmtState::kBootUp, NmtState::kPreOperational}));
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(m_->drive_state(), DriveState::kReadyToSwitchOn);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

TEST_F(JointModuleTest, PreOperationalAnswersWithAmplifierOffThenStartEnables) {
  m_->boot();
  Cycle(0.01);
  CommandMsg c = LastCommand();
  EXPECT_FALSE(c.torque_enable);
  EXPECT_EQ(c.motor_torque_nm, 0.0);
  EXPECT_EQ(c.cycle, cycle_byte(k_));
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(m_->drive_state(), DriveState::kOperationEnabled);
  EXPECT_EQ(Heartbeats().back(), NmtState::kOperational);
  Cycle(0.01);
  EXPECT_TRUE(LastCommand().torque_enable);
}

// An NMT start that overtakes the first sample: pre-operational until a valid
// sample exists (the law starts from a measured angle), then operational.
TEST_F(JointModuleTest, StartBeforeAnySampleWaitsForTheFirstSample) {
  m_->boot();
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  Cycle(0.0, /*sample=*/false);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  EXPECT_FALSE(LastCommand().torque_enable);
  Cycle(0.0);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
}

// The first SENSOR later than the sensor deadline (its cycle ran held) is still
// the measured angle a start waits for: the start goes ahead on it, whether the
// NMT start came before or after it. A lock-step master sends no next SYNC
// before the node is operational, so waiting for the next sample deadlocked.
TEST_F(JointModuleTest, StartTakesAFirstSampleThatCameAfterItsCycleRanHeld) {
  m_->boot();
  Sync(k_ + 1);
  m_->hrt_run_cycle();  // the sensor deadline: held
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  m_->hrt_handle_frame(SensorFrame(k_, 0.02));
  EXPECT_EQ(m_->counters().late, 1u);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(Heartbeats().back(), NmtState::kOperational);
  EXPECT_FALSE(m_->cycle_pending());  // the held cycle is not run again
  Cycle(0.02);
  EXPECT_TRUE(LastCommand().torque_enable);
}

TEST_F(JointModuleTest, LateFirstSampleBeforeTheStartIsTheStartsAngle) {
  m_->boot();
  Sync(k_ + 1);
  m_->hrt_run_cycle();
  m_->hrt_handle_frame(SensorFrame(k_, 0.02));
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
}

// Once the joint has a sample, a late one is counted and not used: the held
// cycle keeps its data, and a wrong cycle's sample is never taken.
TEST_F(JointModuleTest, LateSampleAfterTheFirstChangesNothing) {
  Operational(0.01);
  const double q = m_->last_sample().q_rad;
  Sync(k_ + 1);
  m_->hrt_run_cycle();
  m_->hrt_handle_frame(SensorFrame(k_, 0.5));
  EXPECT_EQ(m_->counters().late, 1u);
  EXPECT_EQ(m_->last_sample().q_rad, q);
}

TEST_F(JointModuleTest, LateSampleOfAnotherCycleIsNeverTheStartsAngle) {
  m_->boot();
  Sync(k_ + 1);
  m_->hrt_run_cycle();
  m_->hrt_handle_frame(SensorFrame(k_ - 1, 0.5));  // the previous cycle's
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->counters().late, 1u);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
}

TEST_F(JointModuleTest, MissingSensorForNCyclesFaultsWithinNPlusOne) {
  const int n = static_cast<int>(cfg_.safety.sensor_fault_cycles);
  ASSERT_EQ(n, 3);
  Operational();
  int cycles_to_fault = 0;
  for (int i = 1; i <= n + 1 && m_->fault() == FaultCode::kNone; ++i) {
    Cycle(0.0, /*sample=*/false);
    cycles_to_fault = i;
  }
  EXPECT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  EXPECT_LE(cycles_to_fault, n + 1);
  EXPECT_EQ(cycles_to_fault, n);  // the Nth held cycle latches it
  EXPECT_EQ(m_->drive_state(), DriveState::kFault);
  EXPECT_EQ(m_->counters().held_cycles, static_cast<uint64_t>(n));
  // Zero torque, amplifier off, in the faulting cycle itself.
  const CommandMsg c = LastCommand();
  EXPECT_FALSE(c.torque_enable);
  EXPECT_EQ(c.motor_torque_nm, 0.0);
  EXPECT_EQ(m_->last_torque_nm(), 0.0);
  // EMCY content (CiA 301 layout).
  const auto emcy = port_.of(MessageType::kEmcy);
  ASSERT_EQ(emcy.size(), 1u);
  EXPECT_EQ(emcy[0].id, 0x081u);
  EXPECT_EQ(emcy[0].len, 8);
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(emcy[0], cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.error_code, 0x8130);  // lifeguard
  EXPECT_EQ(emcy[0].data[0], 0x30);
  EXPECT_EQ(emcy[0].data[1], 0x81);
  EXPECT_EQ(e.error_register, 0x11);  // generic + communication
  EXPECT_EQ(e.fault, FaultCode::kSensorTimeout);
  EXPECT_EQ(e.cycle, cycle_byte(k_));
  EXPECT_EQ(e.detail, static_cast<uint32_t>(n));
}

TEST_F(JointModuleTest, FewerThanNBadCyclesAreHeldAndCountedNotFaulted) {
  Operational();
  Cycle(0.0, true, /*corrupt=*/true);
  Cycle(0.0, true, /*corrupt=*/true);
  Cycle(0.0);
  Cycle(0.0, /*sample=*/false);
  Cycle(0.0, /*sample=*/false);
  Cycle(0.0);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_EQ(m_->counters().held_cycles, 4u);
  EXPECT_EQ(m_->counters().bad_crc, 2u);
  EXPECT_TRUE(port_.of(MessageType::kEmcy).empty());
  EXPECT_TRUE(LastCommand().torque_enable);
}

// The velocity behind the limits spans the cycles since the last valid sample:
// a joint moving at 2.5 rad/s (under the 3 rad/s limit) that loses two samples
// must not read as 7.5 rad/s and fault.
TEST_F(JointModuleTest, VelocityAfterMissingSamplesSpansTheGap) {
  Operational();
  const double v = 2.5, h = cfg_.control.period_s;
  Cycle(1 * v * h);
  Cycle(0.0, /*sample=*/false);
  Cycle(0.0, /*sample=*/false);
  Cycle(4 * v * h);
  EXPECT_NE(m_->fault(), FaultCode::kVelocityLimit);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// The law coasts over the periods it never saw: a held cycle (a
// lost SENSOR frame) or a lost SYNC, and the next sample's velocity is the
// joint's, not the difference over the gap read as one period.
TEST_F(JointModuleTest, LawCoastsOverAHeldCycleAndALostSync) {
  Operational();
  const double v = 0.4, h = cfg_.control.period_s;
  const uint32_t k0 = k_;
  auto q = [&] { return v * (k_ + 1 - k0) * h; };
  // The wire rounds the angle to 7.7e-6 rad: a difference over one period is
  // off by 7.7e-3 rad/s at most, and so is the filtered velocity. Read as one
  // period, a difference over two would be off by 0.61 v = 0.24 rad/s.
  const double tol = 7.7e-3;
  for (int i = 0; i < 30; ++i) Cycle(q());
  ASSERT_NEAR(m_->last_output().velocity, v, tol);
  Cycle(0.0, /*sample=*/false);  // SENSOR lost: held, the law not stepped
  EXPECT_EQ(m_->counters().held_cycles, 1u);
  Cycle(q());
  EXPECT_NEAR(m_->last_output().velocity, v, tol);
  ++k_;  // SYNC k_ + 1 lost: the joint sees k_ + 2 next
  Cycle(q());
  EXPECT_NEAR(m_->last_output().velocity, v, tol);
  EXPECT_EQ(m_->counters().held_cycles, 1u);  // a lost SYNC is no held cycle
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// A sensor frozen with a valid alive counter (frozen_sensor_check.h): the
// N-th valid sample with a bit-identical torque latches kSensorFrozen, EMCY
// 0x7300 with detail N, and the amplifier hears torque off in that cycle.
TEST_F(JointModuleTest, FrozenTorqueReadingForNSamplesFaults) {
  Operational();
  const uint32_t n = static_cast<uint32_t>(cfg_.safety.frozen_sensor_cycles);
  ASSERT_GE(n, 2u);
  for (int i = 0; i < 10; ++i) Cycle(0.001);
  const double tau = 0.731;
  frozen_torque_ = &tau;
  for (uint32_t i = 1; i < n; ++i) {
    Cycle(0.001);
    ASSERT_EQ(m_->fault(), FaultCode::kNone) << "sample " << i;
  }
  EXPECT_TRUE(LastCommand().torque_enable);
  port_.clear();
  Cycle(0.001);  // the N-th identical reading
  EXPECT_EQ(m_->fault(), FaultCode::kSensorFrozen);
  EXPECT_EQ(m_->drive_state(), DriveState::kFault);
  const std::vector<EmcyMsg> e = Emcys();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].fault, FaultCode::kSensorFrozen);
  EXPECT_EQ(e[0].error_code, 0x7300);
  EXPECT_EQ(e[0].detail, n);
  EXPECT_FALSE(LastCommand().torque_enable);
  EXPECT_EQ(m_->counters().faults, 1u);
  // Latched until NMT reset-node; after it the run starts again from one.
  Nmt(NmtCommand::kResetNode);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  Cycle(0.001);
  Nmt(NmtCommand::kStart);
  ASSERT_EQ(m_->nmt_state(), NmtState::kOperational);
  for (uint32_t i = 2; i < n; ++i) Cycle(0.001);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  Cycle(0.001);
  EXPECT_EQ(m_->fault(), FaultCode::kSensorFrozen);
}

// Held cycles between frozen samples do not break the run; a reading that
// changes by one count does.
TEST_F(JointModuleTest, FrozenRunSurvivesHeldCyclesAndEndsOnAChange) {
  Operational();
  const uint32_t n = static_cast<uint32_t>(cfg_.safety.frozen_sensor_cycles);
  double tau = 0.5;
  frozen_torque_ = &tau;
  for (uint32_t i = 1; i < n; ++i) Cycle(0.001);
  tau = 0.501;  // one count: a live sensor
  for (uint32_t i = 1; i < n; ++i) {
    Cycle(0.001);
    if (i % 10 == 0) Cycle(0.0, /*sample=*/false);  // a lost frame now and then
  }
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_GT(m_->counters().held_cycles, 0u);
  Cycle(0.001);  // the N-th identical valid sample
  EXPECT_EQ(m_->fault(), FaultCode::kSensorFrozen);
}

// Before operation a frozen reading latches nothing (the joint never enabled
// the amplifier), as every other sensor fault.
TEST_F(JointModuleTest, FrozenBeforeOperationIsNotLatched) {
  m_->boot();
  const double tau = 0.2;
  frozen_torque_ = &tau;
  for (int i = 0; i < 2 * static_cast<int>(cfg_.safety.frozen_sensor_cycles); ++i) Cycle(0.0);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
}

TEST_F(JointModuleTest, NInvalidCyclesFaultAsSensorInvalid) {
  Operational();
  for (int i = 0; i < 3; ++i) Cycle(0.0, true, /*corrupt=*/true);
  EXPECT_EQ(m_->fault(), FaultCode::kSensorInvalid);
  EXPECT_EQ(m_->counters().bad_crc, 3u);
  EmcyMsg e;
  ASSERT_EQ(port_.of(MessageType::kEmcy).size(), 1u);
  ASSERT_EQ(decode_emcy(port_.of(MessageType::kEmcy)[0], cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.error_code, 0x8200);
  EXPECT_EQ(e.fault, FaultCode::kSensorInvalid);
}

TEST_F(JointModuleTest, FaultIsLatchedUntilResetNodeThenPreOperational) {
  Operational();
  for (int i = 0; i < 3; ++i) Cycle(0.0, false);
  ASSERT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  // Fresh samples, start, stop, pre-op: none of them clears it.
  for (int i = 0; i < 5; ++i) Cycle(0.0);
  Nmt(NmtCommand::kStart);
  Nmt(NmtCommand::kStop);
  Nmt(NmtCommand::kEnterPreOperational);
  Cycle(0.0);
  EXPECT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  EXPECT_EQ(m_->drive_state(), DriveState::kFault);
  EXPECT_FALSE(LastCommand().torque_enable);
  // One EMCY per fault, and the same again for the refused start (the
  // master learns why the node stays pre-operational).
  const auto said = port_.of(MessageType::kEmcy);
  ASSERT_EQ(said.size(), 2u);
  for (const CanFrame& f : said) {
    EmcyMsg e;
    ASSERT_EQ(decode_emcy(f, cfg_.node, &e), DecodeResult::kOk);
    EXPECT_EQ(e.fault, FaultCode::kSensorTimeout);
  }
  port_.clear();
  Nmt(NmtCommand::kResetNode);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  EXPECT_EQ(m_->drive_state(), DriveState::kReadyToSwitchOn);
  // CANopen "error reset" EMCY, then boot-up and pre-operational heartbeats.
  const auto emcy = port_.of(MessageType::kEmcy);
  ASSERT_EQ(emcy.size(), 1u);
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(emcy[0], cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.error_code, 0x0000);
  EXPECT_EQ(e.fault, FaultCode::kNone);
  EXPECT_EQ(Heartbeats(), (std::vector<NmtState>{NmtState::kBootUp, NmtState::kPreOperational}));
  alive_ = AliveCounter();  // not needed by the module (reset), kept in step anyway
  Cycle(0.0);
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  Cycle(0.0);
  EXPECT_TRUE(LastCommand().torque_enable);
}

TEST_F(JointModuleTest, NonFiniteControlOutputFaultsAndNeverReachesTheWire) {
  JointModuleConfig cfg = BenchJoint1();
  const control::SineTerm nan_term{std::numeric_limits<double>::quiet_NaN(), 1.0, 0.0};
  ASSERT_TRUE(cfg.trajectory.set(&nan_term, 1, 1.0));
  Make(cfg);
  Operational();
  Cycle(0.0);
  EXPECT_EQ(m_->fault(), FaultCode::kNonFinite);
  for (int i = 0; i < 5; ++i) Cycle(0.0);
  for (const CanFrame& f : port_.of(MessageType::kCommand)) {
    CommandMsg c;
    ASSERT_EQ(decode_command(f, cfg_.node, &c), DecodeResult::kOk);
    EXPECT_FALSE(c.torque_enable);
    EXPECT_EQ(c.motor_torque_nm, 0.0);
  }
  EXPECT_TRUE(std::isfinite(m_->last_torque_nm()));
}

TEST_F(JointModuleTest, NonFiniteFallbackTorqueIsNotSent) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.fallback_mode = module::FallbackMode::kDamping;
  cfg.safety.fallback_damping_nms_per_rad = std::numeric_limits<double>::quiet_NaN();
  Make(cfg);
  Operational();
  for (int i = 0; i < 3; ++i) Cycle(0.0, false);
  ASSERT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  const size_t before = port_.of(MessageType::kCommand).size();
  Cycle(0.0);
  Cycle(0.0);
  EXPECT_EQ(port_.of(MessageType::kCommand).size(), before);  // NaN torque: no frame at all
  EXPECT_EQ(m_->fault(), FaultCode::kSensorTimeout);          // first cause stays latched
}

TEST_F(JointModuleTest, LimitsAreReportedActiveApartFromFaults) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.status_every_cycles = 2;  // pages 0 and 1 alternate
  Make(cfg);
  Operational(3.05);
  const double v_warn_step = 2.5 * cfg_.control.period_s;  // 2.5 rad/s: above warn, below limit
  Cycle(3.05);
  Cycle(3.05 + v_warn_step);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_TRUE(m_->active_limits() & static_cast<uint8_t>(ActiveLimit::kPosition));
  EXPECT_TRUE(m_->active_limits() & static_cast<uint8_t>(ActiveLimit::kVelocity));
  bool saw_page0 = false;
  for (const CanFrame& f : port_.of(MessageType::kStatus)) {
    StatusMsg s;
    ASSERT_EQ(decode_status(f, cfg_.node, &s), DecodeResult::kOk);
    if (s.page != StatusPage::kDrive) continue;
    saw_page0 = true;
    EXPECT_EQ(s.drive.fault, FaultCode::kNone);
    EXPECT_EQ(s.drive.state, DriveState::kOperationEnabled);
    EXPECT_TRUE(s.drive.active_limits & static_cast<uint8_t>(ActiveLimit::kPosition));
  }
  EXPECT_TRUE(saw_page0);
  // Past the limit: a fault, with its own code.
  Cycle(3.25 + v_warn_step);
  EXPECT_EQ(m_->fault(), FaultCode::kPositionLimit);  // checked before the velocity
}

TEST_F(JointModuleTest, PositionBeyondLimitFaults) {
  Operational(3.1);
  Cycle(3.1);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  Cycle(3.1 + 1e-3);  // 1 rad/s
  Cycle(3.1 + 2e-3);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  for (int i = 3; i < 200 && m_->fault() == FaultCode::kNone; ++i) Cycle(3.1 + i * 1e-3);
  EXPECT_EQ(m_->fault(), FaultCode::kPositionLimit);
}

TEST_F(JointModuleTest, DampingFallbackAppliesCappedDampingTorque) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.fallback_mode = module::FallbackMode::kDamping;
  cfg.safety.fallback_damping_nms_per_rad = 5e-3;
  cfg.safety.fallback_torque_cap_nm = 0.05;
  Make(cfg);
  Operational();
  const double h = cfg_.control.period_s;
  // A velocity-limit fault (4 rad/s > 3), then samples keep coming at 1 rad/s:
  // the fallback damps with this cycle's velocity.
  Cycle(0.0);
  Cycle(4.0 * h);
  ASSERT_EQ(m_->fault(), FaultCode::kVelocityLimit);
  Cycle(5.0 * h);
  CommandMsg c = LastCommand();
  EXPECT_TRUE(c.torque_enable);
  EXPECT_NEAR(c.motor_torque_nm, -5e-3, 2e-5);               // -d * v, one LSB
  EXPECT_EQ(m_->drive_state(), DriveState::kFaultReaction);  // the damping is the reaction
  // A larger gain hits the cap.
  cfg.safety.fallback_damping_nms_per_rad = 0.5;
  Make(cfg);
  alive_ = AliveCounter();
  Operational();
  Cycle(0.0);
  Cycle(4.0 * h);
  ASSERT_EQ(m_->fault(), FaultCode::kVelocityLimit);
  Cycle(5.0 * h);
  c = LastCommand();
  EXPECT_TRUE(c.torque_enable);
  EXPECT_NEAR(c.motor_torque_nm, -0.05, 2e-5);
}

// Without a fresh sample there is no velocity to damp: a held one would be a
// constant push. After a sensor timeout the fallback turns the amplifier off.
TEST_F(JointModuleTest, DampingFallbackWithoutSamplesTurnsTheAmplifierOff) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.fallback_mode = module::FallbackMode::kDamping;
  cfg.safety.fallback_damping_nms_per_rad = 5e-3;
  Make(cfg);
  Operational();
  const double h = cfg_.control.period_s;
  Cycle(0.0);
  Cycle(1.0 * h);  // 1 rad/s
  for (int i = 0; i < 3; ++i) Cycle(0.0, false);
  ASSERT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  for (int i = 0; i < 5; ++i) {
    Cycle(0.0, false);
    const CommandMsg c = LastCommand();
    EXPECT_FALSE(c.torque_enable);
    EXPECT_EQ(c.motor_torque_nm, 0.0);
    EXPECT_EQ(m_->drive_state(), DriveState::kFault);  // torque off: no reaction acts
  }
}

// A joint that faults before it was ever operational keeps its amplifier off,
// whatever the fallback.
TEST_F(JointModuleTest, FaultBeforeOperationNeverEnablesTheAmplifier) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.fallback_mode = module::FallbackMode::kDamping;
  Make(cfg);
  m_->boot();
  Cycle(0.0);
  FlaggedCycle(true, false);
  ASSERT_EQ(m_->fault(), FaultCode::kEncoderFault);
  EXPECT_FALSE(LastCommand().torque_enable);
}

// The sensor board's torque-sensor flag latches its own fault, like the
// encoder's (a mutant that ignored it survived the suite).
TEST_F(JointModuleTest, TorqueSensorFaultFlagLatchesItsFault) {
  Operational();
  Cycle(0.0);
  FlaggedCycle(false, true);
  EXPECT_EQ(m_->fault(), FaultCode::kTorqueSensorFault);
  EXPECT_FALSE(LastCommand().torque_enable);
  const auto emcy = port_.of(MessageType::kEmcy);
  ASSERT_FALSE(emcy.empty());
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(emcy.back(), cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.fault, FaultCode::kTorqueSensorFault);
}

// STATUS (and the heartbeat with it) every status_every_cycles cycles,
// exactly: any 10 N consecutive cycles hold 10 of each.
TEST_F(JointModuleTest, StatusAndHeartbeatEveryStatusPeriodExactly) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.safety.status_every_cycles = 5;
  Make(cfg);
  Operational();
  for (int i = 0; i < 50; ++i) Cycle(0.0);
  EXPECT_EQ(port_.of(MessageType::kStatus).size(), 10u);
  EXPECT_EQ(port_.of(MessageType::kHeartbeat).size(), 10u);
}

// After an NMT reset the joint starts again only from a sample taken after
// it: an NMT start that comes first waits, and the cycle still open from
// before the reset commands nothing (found by tests/fuzz fuzz_module: the
// held cycle re-sent the pre-fault command, enabled).
TEST_F(JointModuleTest, AfterAResetOperationWaitsForAFreshSample) {
  Operational();
  for (int i = 1; i <= 20; ++i) Cycle(1e-3 * i);
  for (int i = 0; i <= cfg_.safety.sensor_fault_cycles && m_->fault() == FaultCode::kNone; ++i) {
    Cycle(0.0, /*sample=*/false);
  }
  ASSERT_NE(m_->fault(), FaultCode::kNone);
  Sync(k_ + 1);  // a cycle open, no sample yet
  Nmt(NmtCommand::kResetNode);
  Nmt(NmtCommand::kStart);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational) << "started from a pre-reset sample";
  port_.clear();
  ASSERT_TRUE(m_->cycle_pending());
  m_->hrt_run_cycle();
  EXPECT_FALSE(LastCommand().torque_enable);
  Cycle(0.02);  // the first sample after the reset starts the pending start
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// --auto-start: operational on the first valid sample, once.
TEST_F(JointModuleTest, AutoStartGoesOperationalOnTheFirstSample) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.auto_start = true;
  Make(cfg);
  m_->boot();
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  Cycle(0.0);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
}

TEST_F(JointModuleTest, LocalTicksWithoutSyncFaultAsSensorTimeout) {
  m_->hrt_local_tick();  // before any SYNC: nothing
  EXPECT_FALSE(m_->cycle_pending());
  Operational();
  const uint32_t k0 = m_->sync_cycle();
  int ticks = 0;
  while (m_->fault() == FaultCode::kNone && ticks < 10) {
    m_->hrt_local_tick();
    ASSERT_TRUE(m_->cycle_pending());
    m_->hrt_run_cycle();
    ++ticks;
  }
  EXPECT_EQ(ticks, 3);
  EXPECT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  EXPECT_EQ(m_->sync_cycle(), k0 + 3);  // cycle index extrapolated
  EXPECT_EQ(m_->counters().local_ticks, 3u);
  EXPECT_FALSE(LastCommand().torque_enable);
}

TEST_F(JointModuleTest, SyncTimeoutFaultsAndTurnsTheAmplifierOff) {
  Operational();
  Cycle(0.0);
  m_->hrt_on_sync_timeout();
  EXPECT_EQ(m_->fault(), FaultCode::kSyncLost);
  EXPECT_FALSE(LastCommand().torque_enable);
  EmcyMsg e;
  ASSERT_EQ(decode_emcy(port_.of(MessageType::kEmcy).back(), cfg_.node, &e), DecodeResult::kOk);
  EXPECT_EQ(e.error_code, 0x8100);
}

// ---- A cycle runs once: repeated, backward and late SYNC frames -------------

TEST_F(JointModuleTest, RepeatedSyncOpensNothing) {
  Operational();
  Cycle(0.0);
  const uint64_t cycles = m_->counters().cycles;
  const size_t cmds = Commands();
  Sync(k_);  // the same counter again (a repeated frame)
  EXPECT_FALSE(m_->cycle_pending());
  EXPECT_EQ(m_->counters().stale_syncs, 1u);
  EXPECT_EQ(m_->counters().cycles, cycles);
  EXPECT_EQ(Commands(), cmds);
  Cycle(0.0);  // the next counter runs as usual
  EXPECT_EQ(m_->counters().cycles, cycles + 1);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// The master restarted (counter back to 0): an operational joint stops, with
// sync_lost detail 1, then answers the new count with the amplifier off.
TEST_F(JointModuleTest, SyncCounterGoingBackFaultsAnOperationalJoint) {
  Operational();
  Cycle(0.0);
  Cycle(0.0);
  alive_ = AliveCounter();  // the restarted board's sequence starts again
  Sync(0);
  k_ = 0;
  EXPECT_EQ(m_->counters().sync_restarts, 1u);
  EXPECT_EQ(m_->fault(), FaultCode::kSyncLost);
  const std::vector<EmcyMsg> e = Emcys();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].detail, 1u);
  m_->hrt_handle_frame(SensorFrame(0, 0.0));
  ASSERT_TRUE(m_->cycle_pending());
  m_->hrt_run_cycle();
  EXPECT_FALSE(LastCommand().torque_enable);
  EXPECT_EQ(LastCommand().cycle, 0);
  EXPECT_EQ(m_->counters().rejected_frames, 0u);  // the new alive sequence is accepted
  // An NMT reset forgets the old count: the next restart is no fault.
  Nmt(NmtCommand::kResetNode);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// A master restart as tools/soak does it: the old master stops, the nodes
// get an NMT reset, a new master counts from 0. The reset forgets the cycle
// the joint had open too: the new count's first SYNC is no late SYNC (a
// real-time-mode count; it was counted here once per restart) and the
// cycle runs on its own sample.
TEST_F(JointModuleTest, ResetThenNewMasterCountsNothing) {
  Operational();
  Cycle(0.0);
  Cycle(0.0);
  Cycle(0.0);
  Nmt(NmtCommand::kResetNode);
  alive_ = AliveCounter();
  k_ = 0;
  Sync(0);
  m_->hrt_handle_frame(SensorFrame(0, 0.0));
  ASSERT_TRUE(m_->cycle_pending());
  m_->hrt_run_cycle();
  EXPECT_EQ(LastCommand().cycle, 0);
  EXPECT_EQ(m_->counters().late_syncs, 0u);
  EXPECT_EQ(m_->counters().sync_restarts, 0u);
  EXPECT_EQ(m_->counters().held_cycles, 0u);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

TEST_F(JointModuleTest, SyncCounterGoingBackBeforeOperationIsFollowed) {
  m_->boot();
  Cycle(0.0);
  Cycle(0.0);
  alive_ = AliveCounter();
  Sync(0);
  k_ = 0;
  EXPECT_EQ(m_->counters().sync_restarts, 1u);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_TRUE(m_->cycle_pending());
  Nmt(NmtCommand::kStart);
  Cycle(0.0);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  EXPECT_TRUE(LastCommand().torque_enable);
}

// Real-time mode: the joint opened cycle k+1 on its own clock; the master's
// SYNC k+1 arrives more than half a period late. Still open: one run, on its
// sample. Already run on held data: the master's count wins, the cycle runs
// on its sample, and the law steps once for it (a held run never steps it).
TEST_F(JointModuleTest, LateSyncOfALocallyOpenedCycle) {
  Operational();
  Cycle(0.0);
  Cycle(1e-3);
  // Still open when the late SYNC comes.
  m_->hrt_local_tick();
  ++k_;
  ASSERT_TRUE(m_->cycle_pending());
  const uint64_t cycles = m_->counters().cycles, held = m_->counters().held_cycles;
  Sync(k_);
  EXPECT_EQ(m_->counters().late_syncs, 1u);
  EXPECT_EQ(m_->counters().cycles, cycles);  // nothing ran on held data
  m_->hrt_handle_frame(SensorFrame(k_, 2e-3));
  ASSERT_TRUE(m_->cycle_ready());
  m_->hrt_run_cycle();
  EXPECT_EQ(m_->counters().cycles, cycles + 1);
  EXPECT_EQ(m_->counters().held_cycles, held);
  EXPECT_EQ(LastCommand().cycle, cycle_byte(k_));
  // Run on held data before the late SYNC comes: the law's output stays.
  m_->hrt_local_tick();
  ++k_;
  m_->hrt_run_cycle();
  const double x3_held = m_->last_output().x3;
  EXPECT_EQ(m_->counters().held_cycles, held + 1);
  Sync(k_);
  EXPECT_EQ(m_->counters().late_syncs, 2u);
  ASSERT_TRUE(m_->cycle_pending());
  m_->hrt_handle_frame(SensorFrame(k_, 3e-3));
  ASSERT_TRUE(m_->cycle_ready());
  m_->hrt_run_cycle();  // the cycle's run on its sample: the law's one step for it
  EXPECT_NE(m_->last_output().x3, x3_held);
  EXPECT_EQ(LastCommand().cycle, cycle_byte(k_));
  EXPECT_EQ(m_->counters().late, 0u);
  Cycle(4e-3);  // and the next SYNC on time
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// A SYNC older than the cycle the joint's clock has open (two local ticks
// ahead of the master): the open cycle's period has not ended, so it is not
// run on held data; one period of the joint's clock counts once.
TEST_F(JointModuleTest, LateSyncOfAnOlderCycleDoesNotRunTheOpenOne) {
  Operational();
  Cycle(0.0);
  m_->hrt_local_tick();  // opens k+1
  m_->hrt_local_tick();  // runs k+1 held, opens k+2
  const uint64_t cycles = m_->counters().cycles, held = m_->counters().held_cycles;
  ASSERT_TRUE(m_->cycle_pending());
  Sync(k_ + 1);  // the master's SYNC for k+1, late
  EXPECT_EQ(m_->counters().late_syncs, 1u);
  EXPECT_EQ(m_->counters().cycles, cycles);
  EXPECT_EQ(m_->counters().held_cycles, held);
  ASSERT_TRUE(m_->cycle_pending());
  EXPECT_EQ(m_->sync_cycle(), k_);
  m_->hrt_handle_frame(SensorFrame(k_, 1e-3));
  ASSERT_TRUE(m_->cycle_ready());
  m_->hrt_run_cycle();
  EXPECT_EQ(m_->counters().held_cycles, held);
  EXPECT_EQ(LastCommand().cycle, cycle_byte(k_));
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// ---- Timing overrun, bus-off, fault reaction --------------------------------

TEST_F(JointModuleTest, NSkippedPeriodsLatchTimingOverrun) {
  const uint32_t n = static_cast<uint32_t>(cfg_.safety.sensor_fault_cycles);
  Operational();
  Cycle(0.0);
  m_->hrt_on_missed_periods(n - 1);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  Cycle(0.0);  // a fresh sample ends the streak
  m_->hrt_on_missed_periods(n - 1);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  m_->hrt_on_missed_periods(1);
  EXPECT_EQ(m_->fault(), FaultCode::kTimingOverrun);
  const std::vector<EmcyMsg> e = Emcys();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].fault, FaultCode::kTimingOverrun);
  EXPECT_EQ(e[0].detail, n);
  EXPECT_EQ(m_->counters().missed_periods, 2u * (n - 1) + 1);
}

// A streak that also holds a period the joint looked at without a sample
// is the sensor's fault, skipped periods included.
TEST_F(JointModuleTest, SkippedPeriodsAfterAHeldCycleCountForTheSensor) {
  const uint32_t n = static_cast<uint32_t>(cfg_.safety.sensor_fault_cycles);
  Operational();
  Cycle(0.0);
  Cycle(0.0, /*sample=*/false);
  m_->hrt_on_missed_periods(n - 1);
  EXPECT_EQ(m_->fault(), FaultCode::kSensorTimeout);
  EXPECT_EQ(Emcys().at(0).detail, n);
}

TEST_F(JointModuleTest, BusOffLatchesAndIsAnnouncedOnRecovery) {
  Operational();
  Cycle(0.0);
  m_->hrt_on_bus_state(CanBusState::kBusOff);
  EXPECT_EQ(m_->fault(), FaultCode::kBusOff);
  EXPECT_EQ(m_->drive_state(), DriveState::kFault);
  EXPECT_EQ(m_->counters().bus_off, 1u);
  m_->hrt_on_bus_state(CanBusState::kErrorActive);
  const std::vector<EmcyMsg> e = Emcys();
  ASSERT_EQ(e.size(), 2u);  // the first one is lost on a real bus-off bus
  for (const EmcyMsg& x : e) {
    EXPECT_EQ(x.error_code, static_cast<uint16_t>(EmcyCode::kBusOffRecovered));
    EXPECT_EQ(x.fault, FaultCode::kBusOff);
  }
  EXPECT_EQ(e[1].detail, 1u);
  Cycle(0.0);
  EXPECT_FALSE(LastCommand().torque_enable);
  Nmt(NmtCommand::kResetNode);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

TEST_F(JointModuleTest, BusOffBeforeOperationIsCountedNotLatched) {
  m_->boot();
  m_->hrt_on_bus_state(CanBusState::kBusOff);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  EXPECT_EQ(m_->counters().bus_off, 1u);
}

// A module with a motor encoder: the MOTOR frame of the cycle, before its
// SENSOR frame, reaches the law as the rotor angle (its ESO observes it);
// without the frame the law reconstructs the rotor from q and the torque.
TEST_F(JointModuleTest, MotorEncoderFrameReachesTheLaw) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.control.torque_sensor_stiffness_nm_per_rad = 1e4;
  cfg.control.torque_sensor_damping_ratio = 0.07;
  cfg.control.position_sensors = control::PositionSensors::kMotor;
  Make(cfg);
  Operational(0.1);
  AliveCounter motor_alive;
  for (int k = 0; k < 400; ++k) {
    Sync(k_ + 1);
    MotorMsg mo;
    mo.theta_rad = 0.101;
    mo.cycle = cycle_byte(k_);
    mo.alive = motor_alive.next();
    CanFrame f;
    ASSERT_TRUE(written(encode_motor(cfg_.node, mo, &f)));
    m_->hrt_handle_frame(f);
    m_->hrt_handle_frame(SensorFrame(k_, 0.1));
    m_->hrt_run_cycle();
  }
  EXPECT_NEAR(m_->last_output().x1, 0.101, 1e-4);
  for (int k = 0; k < 400; ++k) Cycle(0.1);  // no MOTOR frames: q + tau_s / Ks
  EXPECT_NEAR(m_->last_output().x1, 0.1, 1e-4);
}

// The identification mode (identification_mode.h): entered from
// pre-operational only, it drives the amplifier; crossing its span latches
// the position fault with the torque off; its timeout returns the joint to
// pre-operational with the amplifier off.
TEST_F(JointModuleTest, IdentificationIsEnteredFromPreOperationalOnly) {
  m_->boot();
  Nmt(NmtCommand::kEnterIdentification);  // no sample yet: refused
  EXPECT_EQ(m_->drive_state(), DriveState::kReadyToSwitchOn);
  Cycle(0.2);
  Nmt(NmtCommand::kEnterIdentification);
  EXPECT_EQ(m_->drive_state(), DriveState::kIdentification);
  EXPECT_EQ(m_->nmt_state(), NmtState::kOperational);
  Cycle(0.2);
  EXPECT_TRUE(LastCommand().torque_enable);
  Make(BenchJoint1());
  Operational(0.2);
  Nmt(NmtCommand::kEnterIdentification);  // operational: refused
  EXPECT_EQ(m_->drive_state(), DriveState::kOperationEnabled);
}

TEST_F(JointModuleTest, IdentificationSpanCrossedLatchesThePositionFault) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.identification.span_rad = 0.1;
  Identify(cfg, 0.2);
  // 1 rad/s, inside the velocity limit, up to 0.105 rad from the entry angle.
  for (int i = 1; i <= 100; ++i) Cycle(0.2 + 1e-3 * i);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
  for (int i = 101; i <= 105; ++i) Cycle(0.2 + 1e-3 * i);
  EXPECT_EQ(m_->fault(), FaultCode::kPositionLimit);
  EXPECT_FALSE(LastCommand().torque_enable);
  ASSERT_FALSE(Emcys().empty());
  EXPECT_EQ(Emcys().back().fault, FaultCode::kPositionLimit);
}

TEST_F(JointModuleTest, IdentificationTimeoutReturnsToPreOperational) {
  JointModuleConfig cfg = BenchJoint1();
  cfg.identification.timeout_s = 0.005;
  Identify(cfg, 0.0);
  for (int i = 0; i < 10; ++i) Cycle(0.0);
  EXPECT_EQ(m_->nmt_state(), NmtState::kPreOperational);
  EXPECT_FALSE(LastCommand().torque_enable);
  EXPECT_EQ(m_->fault(), FaultCode::kNone);
}

// The monitor's episode goes out as CONTACT frames, event driven: one at the
// onset (active), none while it lasts unchanged, one at its end (a tap).
TEST_F(JointModuleTest, AContactIsReportedAtItsOnsetAndItsEnd) {
  Operational();
  for (int i = 0; i < 4500; ++i) Cycle(0.0);  // the noise window (4 s) first
  ASSERT_TRUE(port_.of(MessageType::kContact).empty());
  contact_nm_ = 0.05 * cfg_.control.gear_ratio * cfg_.control.tau_max_nm;
  for (int i = 0; i < 50; ++i) Cycle(0.0);  // 50 ms: a tap
  contact_nm_ = 0.0;
  for (int i = 0; i < 1000; ++i) Cycle(0.0);  // past gap_s (0.8 s)
  ASSERT_EQ(m_->nmt_state(), NmtState::kOperational);
  std::vector<ContactMsg> sent;
  for (const CanFrame& f : port_.of(MessageType::kContact)) {
    ContactMsg c;
    EXPECT_EQ(decode_contact(f, cfg_.node, &c), DecodeResult::kOk);
    sent.push_back(c);
  }
  ASSERT_GE(sent.size(), 2u);
  EXPECT_TRUE(sent[0].active);
  EXPECT_EQ(sent[0].episode, 1);
  EXPECT_FALSE(sent[1].active);
  EXPECT_EQ(sent[1].episode, 1);
  EXPECT_EQ(sent[1].klass, static_cast<uint8_t>(interaction::ContactClass::kTap));
}

}  // namespace
}  // namespace mrm::module
