// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_loop_latency/master_round.h"

#include <atomic>
#include <memory>
#include <thread>

#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "master/master_loops.h"
#include "master/node_player.h"
#include "runtime/spsc_can_link.h"

namespace mrm::latency {

MasterRound run_master_round(int seconds, int period_us, int priority, int cpu, int player_cpu,
                             int nodes) {
  MasterRound out;
  MonotonicClock clock;
  auto link = std::make_unique<runtime::SpscCanLink>(&clock);
  master::MasterOptions mo;
  mo.nodes = nodes;
  mo.node_timeout_ns = 1'000'000'000;  // timing is measured here, not supervision
  master::LoopOptions lo;
  lo.period_ns = static_cast<int64_t>(period_us) * 1000;
  lo.boot_timeout_ns = 2'000'000'000;
  lo.cycles = static_cast<uint64_t>(seconds) * 1'000'000 / static_cast<uint64_t>(period_us);
  static master::EventRing events;  // nobody reads it: a full ring drops
  master::BusMaster m(mo, link->a(), &events);
  master::MasterStats stats;
  std::atomic<bool> stop_player{false}, stop_loop{false};
  std::thread player([&] {
    if (player_cpu >= 0) pin_to_cpu(player_cpu);
    set_fifo_priority(priority > 1 ? priority - 1 : 1);
    master::NodePlayerOptions po;
    po.nodes = nodes;
    master::play_nodes(link->b(), po, &stop_player);
  });
  std::thread rt([&] {
    RtOptions o;
    o.lock_memory = true;
    o.fifo_priority = priority;
    o.cpu = cpu;
    o.prefault_stack_kib = 64;
    const RtResult r = rt_setup(o);
    if (!r.ok) out.rt_message = r.message;
    master::hrt_run_realtime_master(&m, link->a(), &clock, lo, &stop_loop, &stats);
  });
  rt.join();
  stop_player = true;
  player.join();
  out.loop = stats.loop;
  out.syncs = stats.syncs;
  for (int n = 1; n <= nodes; ++n) out.commands += m.node(n).commands;
  out.operational = m.phase() == master::Phase::kRunning;
  return out;
}

}  // namespace mrm::latency
