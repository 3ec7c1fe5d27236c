// SPDX-License-Identifier: Apache-2.0
// Proves that the simulated modules' cycle loop (sim_bus/modules_only.h,
// hrt_run_modules_only: what `mrm-sim --modules-only` runs against mrm-master
// and the joints on vcan) allocates nothing, takes no mutex and writes nothing
// from its thread once its run is set up as mrm-sim sets it up
// (MetricsAccumulator::reserve).
//
// Why it matters: the modules stand in for the hardware, and their answer to
// a SYNC is timed by the joints' sensor deadline. Before reserve(), the
// metrics' 15 vectors (two joints) doubled together at 32768 kept samples;
// inside user-mode Linux, beside two other runs, that reallocation stalled
// mrm-sim for over a second at cycle 37769 of every 40 s bus run of
// tools/run-bench.sh, and both joints ran a held cycle there.
//
// The other end of the link (the master's SYNC, paced on the COMMANDs as
// mrm-master does in lock-step, and the two joints' real firmware) runs on
// an unarmed thread; the allocation interposer counts per thread.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "hal/monotonic_clock.h"
#include "runtime/spsc_can_link.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/modules_only.h"
#include "tests/support/alloc_interposer.h"
#include "tests/support/shipped_bench.h"
#include "tests/support/temp_path.h"
#include "tests/support/thread_io.h"

namespace mrm::sim {
namespace {

// Past the metrics' 5 s settle time, so that the run keeps samples (2000).
constexpr uint64_t kCycles = 7000;

// The master and the joints: SYNC k, the joints answer cycle k's samples, then
// SYNC k+1. Sets *failed when the modules stop answering. SYNC repeat_at goes
// out twice (a duplicated frame), SYNC skip_at never (a lost one).
constexpr uint32_t kNever = ~0u;
void RunMasterAndJoints(CanPort* port, const BenchConfig* bench, const Situation* sit, int n,
                        std::atomic<bool>* failed, uint32_t repeat_at, uint32_t skip_at) {
  std::vector<std::unique_ptr<module::JointModule>> joints;
  for (int i = 0; i < n; ++i) {
    joints.push_back(std::make_unique<module::JointModule>(
        joint_module_config(*bench, *sit, i, control::ControllerKind::kAdrc), port));
    joints[i]->boot();
  }
  for (uint32_t k = 0; k < kCycles; ++k) {
    if (k == skip_at) continue;
    CanFrame sync;
    encode_sync(SyncMsg{k}, &sync);
    port->hrt_send(sync);
    if (k == repeat_at) port->hrt_send(sync);
    for (auto& j : joints) j->hrt_handle_frame(sync);
    int answered = 0;
    while (answered < n) {
      RxFrame rx;
      if (port->hrt_receive(&rx, 2'000'000'000) != CanRxResult::kFrame) {
        failed->store(true);
        return;
      }
      for (auto& j : joints) {
        j->hrt_handle_frame(rx.frame);
        if (j->cycle_ready()) {
          j->hrt_run_cycle();
          ++answered;
        }
      }
    }
    if (k == 0) {
      CanFrame start;
      encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &start);
      for (auto& j : joints) j->hrt_handle_frame(start);
    }
  }
}

struct Outcome {
  test::AllocCounts counts;
  long long syscw = -1;
  ModulesRun run;
  bool master_failed = false;
  uint64_t metrics_dropped = 0;
};

// One modules-only run of kCycles over a lock-free link; the modules' thread
// is armed around hrt_run_modules_only() only.
Outcome RunModules(bool reserve, uint32_t repeat_at = kNever, uint32_t skip_at = kNever) {
  BenchConfig bench;
  EXPECT_TRUE(test::LoadShippedBench(&bench));
  std::string error;
  const Situation& sit = bench.situations.at("delighting");
  SimulatedModules plant(bench, sit, sit.seed);
  const int n = plant.joints();
  SimEndpoint endpoint(n, bench.amplifier_watchdog_cycles);
  MetricsAccumulator metrics(n, plant.period_s(), plant.disturbance().windows());
  if (reserve) metrics.reserve(kCycles);  // as mrm-sim does
  CsvWriter csv;
  // One file per test: ctest runs the tests of this binary at once.
  const std::string path = test::TempPath("mrm_sim_modules_no_alloc", ".csv");
  EXPECT_TRUE(csv.open(path, n, &error)) << error;

  MonotonicClock clock;
  auto link = std::make_unique<runtime::SpscCanLink>(&clock);
  std::atomic<bool> stop{false}, failed{false};
  Outcome out;
  std::thread other(RunMasterAndJoints, link->b(), &bench, &sit, n, &failed, repeat_at, skip_at);
  std::thread modules([&] {
    const long long w0 = test::ThreadSyscw();
    {
      test::AllocScope armed;
      out.run = hrt_run_modules_only(link->a(), &clock, &plant, &endpoint, &metrics, &csv, kCycles,
                                     {2'000'000'000, 2'000'000'000}, &stop, /*closed=*/nullptr);
      armed.Disarm();
      out.counts = armed.counts();
    }
    const long long w1 = test::ThreadSyscw();
    out.syscw = (w0 < 0 || w1 < 0) ? -1 : w1 - w0;
  });
  modules.join();
  other.join();
  out.master_failed = failed.load();
  out.metrics_dropped = metrics.dropped();
  EXPECT_TRUE(csv.close(&error)) << error;
  return out;
}

// The zero counts below can fail: the interposer of this binary counts an
// allocation on an armed thread.
TEST(SimModulesNoAlloc, TheInterposerCountsAnAllocation) {
  const test::AllocCounts counts = test::CountADeliberateNew();
  EXPECT_GE(counts.new_delete, 2);
}

TEST(SimModulesNoAlloc, ModulesCycleLoopAllocatesNothingOnceReserved) {
  const Outcome o = RunModules(/*reserve=*/true);
  ASSERT_FALSE(o.master_failed) << "the modules stopped answering SYNC";
  EXPECT_EQ(o.run.cycles, kCycles);
  EXPECT_EQ(o.run.closed_on_sync, 0u);  // every cycle closed on its own COMMANDs
  EXPECT_EQ(o.run.tx_fail, 0u);
  EXPECT_EQ(o.counts.c_alloc, 0);
  EXPECT_EQ(o.counts.new_delete, 0);
  EXPECT_EQ(o.counts.mutex, 0);
  EXPECT_EQ(o.syscw, 0);             // the CSV is written by its own thread
  EXPECT_EQ(o.metrics_dropped, 0u);  // every record fit the reserved room
}

// Without the room made up front the loop still allocates nothing: the
// metrics keep no record past the room (none) and count each one, so a run
// set up wrong is seen (mrm-sim fails on it), not stalled in mid-run by a
// vector growing (see MetricsAccumulator::reserve).
TEST(SimModulesNoAlloc, WithoutReserveTheMetricsDropAndCountInsteadOfGrowing) {
  const Outcome o = RunModules(/*reserve=*/false);
  ASSERT_FALSE(o.master_failed);
  EXPECT_EQ(o.run.cycles, kCycles);
  EXPECT_EQ(o.counts.c_alloc + o.counts.new_delete, 0);
  EXPECT_EQ(o.metrics_dropped, 2000u);  // the records past the 5 s settle time
}

// A duplicated SYNC is not a cycle (running it stepped the plant twice and
// sent a second SENSOR frame the joints refuse as stale); a lost SYNC's
// period is still run (the plant does not stand still), and the run ends on
// the master's last counter, not waiting for one more SYNC than it sends
// (all seen under netem in tools/fault-matrix).
TEST(SimModulesOnly, RepeatedSyncIgnoredAndTheRunEndsOnTheMastersLastCounter) {
  const Outcome o = RunModules(/*reserve=*/true, /*repeat_at=*/100, /*skip_at=*/200);
  ASSERT_FALSE(o.master_failed);
  EXPECT_EQ(o.run.repeated_syncs, 1u);
  EXPECT_EQ(o.run.syncs, kCycles - 1);
  EXPECT_EQ(o.run.lost_syncs, 1u);   // SYNC 200's period run without commands
  EXPECT_EQ(o.run.cycles, kCycles);  // the plant's time is the master's counter
  EXPECT_EQ(o.run.closed_on_sync, 0u);
  EXPECT_FALSE(o.run.master_silent);
}

}  // namespace
}  // namespace mrm::sim
