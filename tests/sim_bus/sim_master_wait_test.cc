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

#include "bench_config/bench_loader.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/metrics.h"
#include "sim_bus/modules_only.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"
#include "tests/support/shipped_bench.h"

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

TEST(SimMasterWait, TheFirstSyncHasItsOwnWait) {
  BenchConfig bench;
  ASSERT_TRUE(test::LoadShippedBench(&bench));
  const Situation& sit = bench.situations.at("delighting");
  SimulatedModules plant(bench, sit, sit.seed);
  SimEndpoint endpoint(plant.joints(), bench.amplifier_watchdog_cycles);
  MetricsAccumulator metrics(plant.joints(), plant.period_s(), plant.disturbance().windows());
  CsvWriter csv;  // not opened: writes nothing
  StillClock clock;
  SilentBus bus(&clock);
  const std::atomic<bool> stop{false};
  constexpr int64_t kFirst = 300'000'000'000, kBetween = 30'000'000'000;
  const ModulesRun r = hrt_run_modules_only(&bus, &clock, &plant, &endpoint, &metrics, &csv, 1000,
                                            {kFirst, kBetween}, &stop, /*closed=*/nullptr);
  EXPECT_TRUE(r.master_silent);
  EXPECT_EQ(r.syncs, 0u);
  // It waited the first SYNC's wait, not the 30 s between two.
  EXPECT_GE(clock.hrt_now_ns(), kFirst);
  EXPECT_LT(clock.hrt_now_ns(), kFirst + kBetween);
}

}  // namespace
}  // namespace mrm::sim
