// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_loop_latency/master_round.h"

#include <atomic>
#include <memory>
#include <thread>

#include "firmware/protocol/codec.h"
#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "master/master_loops.h"
#include "runtime/spsc_can_link.h"

namespace mrm::latency {

namespace {

// The joints' side of the bus, answering like JointModule does.
void play_joints(CanPort* port, int nodes, const std::atomic<bool>* stop) {
  CanFrame f;
  for (int n = 1; n <= nodes; ++n) {
    encode_heartbeat(static_cast<uint8_t>(n), HeartbeatMsg{NmtState::kPreOperational}, &f);
    port->hrt_send(f);
  }
  uint8_t alive = 0;
  while (!stop->load(std::memory_order_relaxed)) {
    RxFrame rx;
    if (port->hrt_receive(&rx, 1'000'000) != CanRxResult::kFrame) continue;
    const FrameKind k = classify(rx.frame.id);
    SyncMsg sync;
    NmtMsg nmt;
    if (k.type == MessageType::kSync && decode_sync(rx.frame, &sync) == DecodeResult::kOk) {
      alive = static_cast<uint8_t>((alive + 1) & 0xF);
      for (int n = 1; n <= nodes; ++n) {
        CommandMsg c;
        c.cycle = cycle_byte(sync.counter);
        c.alive = alive;
        encode_command(static_cast<uint8_t>(n), c, &f);
        port->hrt_send(f);
      }
    } else if (k.type == MessageType::kNmt && decode_nmt(rx.frame, &nmt) == DecodeResult::kOk &&
               nmt.command == NmtCommand::kStart) {
      encode_heartbeat(nmt.node, HeartbeatMsg{NmtState::kOperational}, &f);
      port->hrt_send(f);
    }
  }
}

}  // namespace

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
    play_joints(link->b(), nodes, &stop_player);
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
