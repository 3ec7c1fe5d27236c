// SPDX-License-Identifier: Apache-2.0
// mrm-sim --modules-only waits for the master: longer for its first SYNC (the
// master starts after every joint is up) than between two SYNCs (the master
// is gone). A bus that never carries a frame and a clock that moves only
// while the modules wait on it: deterministic, no wall time.
//
// The regression (campaign of 2026-12-18, hil.fd_two_buses12): one 30 s wait
// for both ran out while 12 joint processes started in a loaded UML, and the
// simulator left before the master's first SYNC.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <deque>
#include <memory>

#include "bench_config/bench_loader.h"
#include "firmware/protocol/codec.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/metrics.h"
#include "sim_bus/modules_only.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"
#include "tests/support/shipped_bench.h"
#include "tests/support/temp_path.h"

namespace mrm::sim {
namespace {

class StillClock final : public Clock {
 public:
  int64_t hrt_now_ns() noexcept override { return now_; }
  void hrt_sleep_until(int64_t deadline_ns) noexcept override {
    if (deadline_ns > now_) now_ = deadline_ns;
  }
  void advance(int64_t ns) noexcept { now_ += ns; }

 private:
  int64_t now_ = 0;
};

// Nothing ever arrives; a receive waits its whole timeout on the clock.
class SilentBus final : public CanPort {
 public:
  explicit SilentBus(StillClock* clock) : clock_(clock) {}
  CanTxResult hrt_send(const CanFrame&) noexcept override { return CanTxResult::kOk; }
  CanRxResult hrt_receive(RxFrame*, int64_t timeout_ns) noexcept override {
    if (timeout_ns > 0) clock_->advance(timeout_ns);
    return CanRxResult::kTimeout;
  }
  CanRxResult hrt_receive_burst(RxFrame*, size_t, size_t* n, int64_t timeout_ns) noexcept override {
    *n = 0;
    return hrt_receive(nullptr, timeout_ns);
  }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }

 private:
  StillClock* clock_;
};

// The shipped bench's modules (delighting) and what their loop writes to.
struct Modules {
  Modules() : ok(test::LoadShippedBench(&bench)) {
    const Situation& sit = bench.situations.at("delighting");
    plant = std::make_unique<SimulatedModules>(bench, sit, sit.seed);
    endpoint = std::make_unique<SimEndpoint>(plant->joints(), bench.amplifier_watchdog_cycles);
    metrics = std::make_unique<MetricsAccumulator>(plant->joints(), plant->period_s(),
                                                   plant->disturbance().windows());
  }
  BenchConfig bench;
  bool ok;
  std::unique_ptr<SimulatedModules> plant;
  std::unique_ptr<SimEndpoint> endpoint;
  std::unique_ptr<MetricsAccumulator> metrics;
};

TEST(SimMasterWait, TheFirstSyncHasItsOwnWait) {
  Modules m;
  ASSERT_TRUE(m.ok);
  CsvWriter csv;  // not opened: writes nothing
  StillClock clock;
  SilentBus bus(&clock);
  const std::atomic<bool> stop{false};
  constexpr int64_t kFirst = 300'000'000'000, kBetween = 30'000'000'000;
  const ModulesRun r =
      hrt_run_modules_only(&bus, &clock, m.plant.get(), m.endpoint.get(), m.metrics.get(), &csv,
                           1000, {kFirst, kBetween}, &stop, /*closed=*/nullptr);
  EXPECT_TRUE(r.master_silent);
  EXPECT_EQ(r.syncs, 0u);
  // It waited the first SYNC's wait, not the 30 s between two.
  EXPECT_GE(clock.hrt_now_ns(), kFirst);
  EXPECT_LT(clock.hrt_now_ns(), kFirst + kBetween);
}

// The master's lock-step bus for `cycles` SYNCs, each answered by both
// joints' COMMAND, as the modules receive it; one SYNC or one COMMAND lost.
// The master's end is an event on the script: *ended is set as the modules
// take the frame `ended_at` frames before the last (frames still queued, as
// when mrm-lab's SIGUSR1 overtakes them), then the bus is silent and a
// receive waits its whole timeout on the clock.
class ScriptedMaster final : public CanPort {
 public:
  ScriptedMaster(StillClock* clock, uint32_t cycles, uint32_t lost_sync, uint32_t lost_cmd,
                 std::atomic<bool>* ended, size_t ended_at)
      : clock_(clock), ended_(ended), ended_at_(ended_at) {
    AliveCounter alive[2];
    for (uint32_t k = 0; k < cycles; ++k) {
      CanFrame f;
      if (k != lost_sync) {
        encode_sync(SyncMsg{k}, &f);
        q_.push_back(f);
      }
      for (uint8_t node = 1; node <= 2; ++node) {
        CommandMsg m;
        m.cycle = cycle_byte(k);
        m.alive = alive[node - 1].next();
        encode_command(node, m, &f);
        if (!(k == lost_cmd && node == 2)) q_.push_back(f);
      }
    }
  }
  CanTxResult hrt_send(const CanFrame&) noexcept override { return CanTxResult::kOk; }
  CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override {
    if (q_.size() == ended_at_) ended_->store(true);
    if (q_.empty()) {
      if (timeout_ns > 0) clock_->advance(timeout_ns);
      return CanRxResult::kTimeout;
    }
    out->frame = q_.front();
    q_.pop_front();
    return CanRxResult::kFrame;
  }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }

 private:
  StillClock* clock_;
  std::atomic<bool>* ended_;
  size_t ended_at_;
  std::deque<CanFrame> q_;
};

struct EndOfRun {
  ModulesRun run;
  int64_t waited_ns;
  uint64_t missed;
};

constexpr uint32_t kNone = ~0u;
constexpr uint32_t kCycles = 200;
constexpr int64_t kBetweenNs = 30'000'000'000;

EndOfRun RunToTheEnd(uint32_t lost_sync, uint32_t lost_cmd, size_t ended_at) {
  Modules m;
  EXPECT_TRUE(m.ok);
  m.metrics->reserve(kCycles);
  CsvWriter csv;
  std::string error;
  // One file per run: ctest runs the tests of this binary at once.
  const std::string path = test::TempPath("mrm_sim_master_end", ".csv");
  EXPECT_TRUE(csv.open(path, m.plant->joints(), &error)) << error;
  StillClock clock;
  std::atomic<bool> ended{false};
  ScriptedMaster bus(&clock, kCycles, lost_sync, lost_cmd, &ended, ended_at);
  const std::atomic<bool> stop{false};
  MasterWait wait{kBetweenNs, kBetweenNs, &ended};
  EndOfRun e;
  e.run = hrt_run_modules_only(&bus, &clock, m.plant.get(), m.endpoint.get(), m.metrics.get(), &csv,
                               kCycles, wait, &stop, nullptr);
  e.waited_ns = clock.hrt_now_ns();
  e.missed = m.endpoint->counters().missed;
  EXPECT_TRUE(csv.close(&error)) << error;
  std::remove(path.c_str());
  return e;
}

// The master's last SYNC lost: the run ends when the master does, with the
// cycle run without commands, not after the 30 s wait for it.
TEST(SimMasterWait, ALostLastSyncEndsTheRunWhenTheMasterEnds) {
  const EndOfRun e = RunToTheEnd(kCycles - 1, kNone, /*ended_at=*/2);
  EXPECT_FALSE(e.run.master_silent);
  EXPECT_TRUE(e.run.master_ended);
  EXPECT_EQ(e.run.cycles, kCycles);
  EXPECT_EQ(e.run.last_counter, kCycles - 2);
  EXPECT_EQ(e.run.lost_at_end, 1u);
  EXPECT_EQ(e.run.lost_syncs, 1u);
  EXPECT_EQ(e.missed, 2u);  // both joints' commands for the lost SYNC
  EXPECT_LT(e.waited_ns, kBetweenNs);
}

// A last COMMAND lost: the open cycle closes with what came.
TEST(SimMasterWait, ALostLastCommandEndsTheRunWhenTheMasterEnds) {
  const EndOfRun e = RunToTheEnd(kNone, kCycles - 1, /*ended_at=*/1);
  EXPECT_TRUE(e.run.master_ended);
  EXPECT_EQ(e.run.cycles, kCycles);
  EXPECT_EQ(e.run.last_counter, kCycles - 1);
  EXPECT_EQ(e.run.closed_at_end, 1u);
  EXPECT_EQ(e.run.lost_at_end, 0u);
  EXPECT_EQ(e.missed, 1u);
  EXPECT_LT(e.waited_ns, kBetweenNs);
}

// The master ends while its last frames are still queued: taken, the run as
// if the flag had not come (no cycle closed early, nothing lost).
TEST(SimMasterWait, QueuedFramesAreTakenBeforeTheEnd) {
  const EndOfRun e = RunToTheEnd(kNone, kNone, /*ended_at=*/3);
  EXPECT_FALSE(e.run.master_ended);  // the last cycle closed on its commands
  EXPECT_EQ(e.run.cycles, kCycles);
  EXPECT_EQ(e.run.closed_at_end, 0u);
  EXPECT_EQ(e.missed, 0u);
  EXPECT_EQ(e.waited_ns, 0);
}

// Without the master's end the lost last SYNC still costs the whole wait
// (the reference the two above are measured against).
TEST(SimMasterWait, WithoutTheMastersEndTheWaitRunsOut) {
  const EndOfRun e = RunToTheEnd(kCycles - 1, kNone, /*ended_at=*/~size_t{0});
  EXPECT_TRUE(e.run.master_silent);
  EXPECT_FALSE(e.run.master_ended);
  EXPECT_EQ(e.run.cycles, kCycles - 1);
  EXPECT_GE(e.waited_ns, kBetweenNs);
}

}  // namespace
}  // namespace mrm::sim
