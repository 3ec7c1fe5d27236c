// SPDX-License-Identifier: Apache-2.0
// The fault matrix's attackers in one process (sim_bus/bus_intruder.h), on
// the 6-joint CAN FD chain, each with authentication off and on: a node
// that replays the frames it recorded, one that forges COMMAND and NMT
// frames with valid CRCs and alive counters, one that floods SYNC. Off,
// each test states what the attack achieves; on, every intruded frame is
// refused and counted, no forged torque reaches an amplifier, and tracking
// stays within 1.05x of the clean run. The figures are printed (one line a
// run) for docs/authentication.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <memory>

#include "bench_config/bench_loader.h"
#include "firmware/auth/secoc.h"
#include "firmware/protocol/codec.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::sim {
namespace {

constexpr double kDuration = 8.0;       // metrics from 5 s (MetricsOptions::settle_s)
constexpr uint32_t kAttackFrom = 2000;  // cycle: the arm is running

// Replays, from kAttackFrom on, the frames it heard 1000 cycles before.
class Replayer final : public BusIntruder {
 public:
  void hear(const CanFrame& f) override { heard_.push_back({now_, f}); }
  void act(uint32_t cycle, std::vector<CanFrame>* out) override {
    now_ = cycle;
    if (cycle < kAttackFrom) return;
    while (!heard_.empty() && heard_.front().first + 1000 <= cycle) {
      if (heard_.front().first + 1000 == cycle) out->push_back(heard_.front().second);
      heard_.pop_front();
    }
  }

 private:
  uint32_t now_ = 0;
  std::deque<std::pair<uint32_t, CanFrame>> heard_;
};

// Knows the DBC: forges joint 1's COMMAND for the cycle (full torque, the
// alive counter after the last it heard, a valid CRC) ahead of the real one,
// and every 500 cycles an NMT stop to all. On an authenticated bus it sends
// the authenticated length with a tag under a key of its own.
class Forger final : public BusIntruder {
 public:
  explicit Forger(BusFormat fmt, bool auth) : fmt_(fmt), auth_(auth) {
    uint8_t k[auth::kKeyBytes] = {0x42};
    key_.set_key(k);
  }
  void hear(const CanFrame& f) override {
    CommandMsg m;
    CanFrame plain = f;
    plain.len = wire::kCommandFdDlc;
    if (f.id == command_id(1) &&
        decode_command(auth_ ? plain : f, 1, &m, fmt_) == DecodeResult::kOk)
      alive_ = m.alive;
  }
  void act(uint32_t cycle, std::vector<CanFrame>* out) override {
    if (cycle < kAttackFrom) return;
    CommandMsg m;
    m.motor_torque_nm = 0.6;
    m.cycle = cycle_byte(cycle);
    m.alive = static_cast<uint8_t>((alive_ + 1) % (wire::kAliveMax + 1));
    m.torque_enable = true;
    CanFrame f;
    ASSERT_TRUE(written(encode_command(1, m, &f, fmt_)));
    if (auth_) auth::hrt_protect(&f, key_, {1, cycle});
    out->push_back(f);
    if (cycle % 500 == 0) {
      ASSERT_TRUE(written(encode_nmt({NmtCommand::kStop, 0}, &f, fmt_)));
      if (auth_) auth::hrt_protect(&f, key_, {2, cycle});  // even a higher epoch
      out->push_back(f);
    }
  }

 private:
  BusFormat fmt_;
  bool auth_;
  auth::Cmac key_;
  uint8_t alive_ = 0;
};

// Floods SYNC: ten a cycle, counters running ahead of the master's.
class SyncFlooder final : public BusIntruder {
 public:
  explicit SyncFlooder(BusFormat fmt, bool auth) : fmt_(fmt), auth_(auth) {
    uint8_t k[auth::kKeyBytes] = {0x17};
    key_.set_key(k);
  }
  void hear(const CanFrame&) override {}
  void act(uint32_t cycle, std::vector<CanFrame>* out) override {
    if (cycle < kAttackFrom) return;
    for (uint32_t i = 1; i <= 10; ++i) {
      CanFrame f;
      ASSERT_TRUE(written(encode_sync({cycle + i}, &f, fmt_)));
      if (auth_) auth::hrt_protect(&f, key_, {1, cycle + i});
      out->push_back(f);
    }
  }

 private:
  BusFormat fmt_;
  bool auth_;
  auth::Cmac key_;
};

struct Outcome {
  double worst_rms = 0;  // the largest joint's rms e
  uint64_t joint_auth = 0, amp_auth = 0, doubled = 0, faults = 0, stale_syncs = 0,
           sync_restarts = 0, not_operational = 0;
};

class Intruders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    ASSERT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/chain_6joint.yaml", &bench_, &error))
        << error;
    ASSERT_EQ(bench_.bus.format, BusFormat::kFd);
    for (int n = 0; n <= bench_.n(); ++n) {
      arm::Key k{};
      for (size_t b = 0; b < k.size(); ++b) k[b] = static_cast<uint8_t>(13 * n + 7 * b + 1);
      bench_.bus.keys[n] = k;
    }
    bench_.bus.key_file = "(test keys)";
  }
  Outcome Run(bool authenticate, BusIntruder* intruder, const char* what) {
    BenchConfig b = bench_;
    b.bus.authenticate = authenticate;
    RunSpec spec;
    spec.bench = &b;
    spec.situation = &b.situations.at("sadness");
    spec.duration_s = kDuration;
    spec.intruder = intruder;
    const RunResult r = run_lockstep(spec);
    EXPECT_TRUE(r.ok) << r.error;
    Outcome o;
    for (const JointMetrics& j : r.joints) o.worst_rms = std::max(o.worst_rms, j.rms_pos_err_rad);
    for (const module::ModuleCounters& c : r.modules) {
      o.joint_auth += c.auth_failed;
      o.faults += c.faults;
      o.stale_syncs += c.stale_syncs;
      o.sync_restarts += c.sync_restarts;
    }
    o.amp_auth = r.endpoint.auth_failed;
    o.doubled = r.endpoint.doubled;
    std::printf(
        "intruder %-7s auth %-3s: worst rms e %.4e rad, joint auth refusals %llu, amplifier auth "
        "refusals %llu, doubled %llu, faults %llu, stale_syncs %llu, sync_restarts %llu\n",
        what, authenticate ? "on" : "off", o.worst_rms, (unsigned long long)o.joint_auth,
        (unsigned long long)o.amp_auth, (unsigned long long)o.doubled, (unsigned long long)o.faults,
        (unsigned long long)o.stale_syncs, (unsigned long long)o.sync_restarts);
    return o;
  }
  void ExpectUnharmed(const Outcome& attacked, const Outcome& clean) {
    EXPECT_LE(attacked.worst_rms, 1.05 * clean.worst_rms);
    EXPECT_EQ(attacked.doubled, 0u);  // no forged command taken beside the joint's
    EXPECT_EQ(attacked.faults, 0u);
    EXPECT_EQ(attacked.sync_restarts, 0u);
  }
  // The clean authenticated run, and the attack with authentication off
  // and on; the authenticated attack leaves the arm as the clean run.
  struct Attacked {
    Outcome clean, off, on;
  };
  Attacked Attack(BusIntruder* off, BusIntruder* on, const char* what) {
    Attacked r{Run(true, nullptr, "none"), Run(false, off, what), Run(true, on, what)};
    ExpectUnharmed(r.on, r.clean);
    return r;
  }
  static BenchConfig bench_;
};
BenchConfig Intruders::bench_;

TEST_F(Intruders, CleanRunsAgree) {
  const Outcome off = Run(false, nullptr, "none"), on = Run(true, nullptr, "none");
  EXPECT_EQ(off.worst_rms, on.worst_rms);  // authentication changes no control
  EXPECT_EQ(on.joint_auth + on.amp_auth, 0u);
}

TEST_F(Intruders, Replay) {
  Replayer a, b;
  const Attacked r = Attack(&a, &b, "replay");
  // Off: the recorded SYNCs send the counter back: every joint takes it as
  // a master restart while operational and faults.
  EXPECT_GT(r.off.sync_restarts, 0u);
  EXPECT_GT(r.off.faults, 0u);
  EXPECT_GT(r.on.joint_auth, 0u);  // every replayed SYNC and SENSOR
  EXPECT_GT(r.on.amp_auth, 0u);    // every replayed COMMAND
}

TEST_F(Intruders, ForgedCommandAndNmt) {
  Forger a(BusFormat::kFd, false), b(BusFormat::kFd, true);
  const Attacked r = Attack(&a, &b, "forge");
  // Off: the forged COMMAND answers the SYNC the joint has open, so the joint
  // takes it for a twin with its id and latches duplicate_node (torque off);
  // the amplifier then refuses the forger's torque after the fault's EMCY
  // (implausible), and the NMT stop halts every joint.
  EXPECT_GT(r.off.faults, 0u);
  EXPECT_GT(r.off.worst_rms, 1.05 * r.clean.worst_rms);
  EXPECT_GT(r.on.amp_auth, 0u);
  EXPECT_GT(r.on.joint_auth, 0u);  // the NMT stops
}

TEST_F(Intruders, SyncFlood) {
  SyncFlooder a(BusFormat::kFd, false), b(BusFormat::kFd, true);
  const Attacked r = Attack(&a, &b, "flood");
  EXPECT_GT(r.off.worst_rms, 1.05 * r.clean.worst_rms);  // cycles jump ahead of the plant
  EXPECT_GE(r.on.joint_auth, 10u * (static_cast<uint64_t>(kDuration * 1000) - kAttackFrom));
}

}  // namespace
}  // namespace mrm::sim
