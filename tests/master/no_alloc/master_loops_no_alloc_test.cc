// SPDX-License-Identifier: Apache-2.0
// Proves that mrm-master's SYNC loops (master/master_loops.h, both clocks:
// hrt_run_realtime_master and hrt_run_lockstep_master) allocate nothing, take
// no mutex and write nothing from their thread: the boot wait, the NMT start
// sequence, thousands of cycles with every node's COMMAND, and a node that
// falls silent (lost, the pre-operational policy sends NMT, events go to the
// ring until it is full).
//
// The nodes are played on an unarmed thread over the lock-free link
// (runtime/spsc_can_link.h); the allocation interposer counts per thread
// (tests/support/alloc_interposer.h), the write system calls come from
// /proc/thread-self/io.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "hal/monotonic_clock.h"
#include "master/master_loops.h"
#include "master/node_player.h"
#include "runtime/spsc_can_link.h"
#include "tests/support/alloc_interposer.h"
#include "tests/support/thread_io.h"

namespace mrm::master {
namespace {

constexpr int kNodes = 2;
constexpr uint64_t kCycles = 3000;
constexpr uint32_t kNever = ~0u;

struct Outcome {
  test::AllocCounts counts;
  long long syscw = -1;
  LoopEnd end = LoopEnd::kBootTimeout;
  MasterStats stats;
  Phase phase = Phase::kWaitBoot;
  uint8_t halt_node = 0;
  uint64_t events = 0;  // taken from the ring after the run, dropped ones included
};

// One run of kCycles; the master's thread is armed around the loop only.
Outcome RunMaster(bool realtime, uint32_t silent_from) {
  MonotonicClock clock;
  auto link = std::make_unique<runtime::SpscCanLink>(&clock);
  MasterOptions mo;
  mo.nodes = kNodes;
  // A node lost only when it means it: the silent one after 100 ms, a loaded
  // machine's stall of the player thread well below the 1 s otherwise.
  mo.node_timeout_ns = silent_from == kNever ? 1'000'000'000 : 100'000'000;
  LoopOptions lo;
  lo.period_ns = 1'000'000;
  lo.boot_timeout_ns = 5'000'000'000;
  // Lock-step: a cycle closes on its COMMANDs. Where every node answers, a
  // timeout would mean a lost frame, not a slow player thread, so the wait is
  // long enough that a loaded machine's stall never reaches it; the silent
  // node's cycles wait it out until the node is lost.
  lo.lockstep_timeout_ns = silent_from == kNever ? 5'000'000'000 : 20'000'000;
  lo.cycles = kCycles;
  auto events = std::make_unique<EventRing>();
  auto master = std::make_unique<BusMaster>(mo, link->a(), events.get());
  std::atomic<bool> stop_nodes{false};
  const std::atomic<bool> stop_loop{false};
  NodePlayerOptions po;
  po.nodes = kNodes;
  po.silent_node = 2;
  po.silent_from = silent_from;
  std::thread nodes(play_nodes, link->b(), po, &stop_nodes);
  Outcome out;
  std::thread loop([&] {
    const long long w0 = test::ThreadSyscw();
    {
      test::AllocScope armed;
      out.end = realtime ? hrt_run_realtime_master(master.get(), link->a(), &clock, lo, &stop_loop,
                                                   &out.stats)
                         : hrt_run_lockstep_master(master.get(), link->a(), &clock, lo, &stop_loop,
                                                   &out.stats);
      armed.Disarm();
      out.counts = armed.counts();
    }
    const long long w1 = test::ThreadSyscw();
    out.syscw = (w0 < 0 || w1 < 0) ? -1 : w1 - w0;
  });
  loop.join();
  stop_nodes = true;
  nodes.join();
  out.phase = master->phase();
  out.halt_node = master->halt_node();
  MasterEvent e;
  while (events->hrt_pop(&e)) ++out.events;
  out.events += events->dropped();
  return out;
}

void ExpectNothingFromTheLoopThread(const Outcome& o) {
  EXPECT_EQ(o.counts.c_alloc, 0) << "malloc-family calls from the loop thread";
  EXPECT_EQ(o.counts.new_delete, 0) << "operator new/delete from the loop thread";
  EXPECT_EQ(o.counts.mutex, 0) << "mutex locks from the loop thread";
  EXPECT_EQ(o.syscw, 0) << "write system calls from the loop thread";
}

// The zero counts below can fail: the interposer of this binary counts an
// allocation on an armed thread.
TEST(MasterLoopsNoAlloc, TheInterposerCountsAnAllocation) {
  const test::AllocCounts counts = test::CountADeliberateNew();
  EXPECT_GE(counts.new_delete, 2);
}

TEST(MasterLoopsNoAlloc, RealtimeLoopAllocatesNothing) {
  const Outcome o = RunMaster(/*realtime=*/true, kNever);
  ASSERT_EQ(o.end, LoopEnd::kDone);
  EXPECT_EQ(o.stats.syncs, kCycles);
  EXPECT_EQ(o.phase, Phase::kRunning);  // the start sequence ran inside the loop
  EXPECT_GT(o.stats.frames, kCycles);
  ExpectNothingFromTheLoopThread(o);
}

TEST(MasterLoopsNoAlloc, LockstepLoopAllocatesNothing) {
  const Outcome o = RunMaster(/*realtime=*/false, kNever);
  ASSERT_EQ(o.end, LoopEnd::kDone);
  EXPECT_EQ(o.stats.syncs, kCycles);
  EXPECT_EQ(o.stats.lockstep_timeouts, 0u);  // every cycle closed on its COMMANDs
  EXPECT_EQ(o.phase, Phase::kRunning);
  ExpectNothingFromTheLoopThread(o);
}

// A node lost in mid-run: the policy's NMT and the events leave from the loop
// thread too.
TEST(MasterLoopsNoAlloc, RealtimeLoopWithALostNodeAllocatesNothing) {
  const Outcome o = RunMaster(/*realtime=*/true, /*silent_from=*/1000);
  ASSERT_EQ(o.end, LoopEnd::kDone);
  EXPECT_EQ(o.phase, Phase::kHalted);
  EXPECT_GT(o.events, 0u);
  ExpectNothingFromTheLoopThread(o);
}

TEST(MasterLoopsNoAlloc, LockstepLoopWithALostNodeAllocatesNothing) {
  const Outcome o = RunMaster(/*realtime=*/false, /*silent_from=*/1000);
  ASSERT_EQ(o.end, LoopEnd::kDone);
  EXPECT_EQ(o.phase, Phase::kHalted);
  EXPECT_EQ(o.halt_node, 2);  // lock-step never blames a node that answered the open cycle
  EXPECT_GT(o.stats.lockstep_timeouts, 0u);  // the cycles until node 2 was lost
  EXPECT_GT(o.events, 0u);
  ExpectNothingFromTheLoopThread(o);
}

}  // namespace
}  // namespace mrm::master
