// SPDX-License-Identifier: Apache-2.0
#include "master/master_loops.h"

#include <algorithm>

#include "firmware/protocol/codec.h"

namespace mrm::master {

namespace {

bool hrt_send_sync(CanPort* port, uint32_t counter, BusMaster* m, MasterStats* st) noexcept {
  CanFrame f;
  m->hrt_sync_frame(counter, &f);
  for (int i = 0; i < 100; ++i) {  // a full vcan queue is transient
    const CanTxResult r = port->hrt_send(f);
    if (r == CanTxResult::kOk) {
      ++st->syncs;
      return true;
    }
    if (r == CanTxResult::kError) break;
  }
  ++st->sync_tx_failures;
  return false;
}

// Frames until `until_ns`, or until done() holds; the bus is polled as quiet
// whenever a wait ends without a frame, and whenever the queue is found
// drained from `drained_from_ns` on (the nodes had kQuietGraceNs to answer).
constexpr int64_t kQuietGraceNs = 20'000'000;
template <typename Done>
void hrt_receive_until(BusMaster* m, CanPort* port, Clock* clock, int64_t until_ns,
                       int64_t drained_from_ns, Done hrt_done, MasterStats* st) noexcept {
  for (;;) {
    if (hrt_done()) return;
    const int64_t now = clock->hrt_now_ns();
    if (now >= until_ns) return;
    RxFrame rx;
    CanRxResult r = CanRxResult::kTimeout;
    if (now >= drained_from_ns) {
      // The queue drained (nothing pending could prove a node alive): the
      // timeouts are judged before the wait. Judged only after a wait that
      // ended without a frame, a babbler faster than the 20 ms wait kept every
      // timeout from firing: a node that never went operational stalled
      // the start sequence for good (tests/master/babbler_start_test.cc).
      r = port->hrt_receive(&rx, 0);
      if (r != CanRxResult::kFrame) {
        if (r == CanRxResult::kError) ++st->rx_errors;
        m->hrt_poll(now, true);
        if (hrt_done()) return;
      }
    }
    // Wake at least every 20 ms: node timeouts and the stop flag.
    if (r != CanRxResult::kFrame)
      r = port->hrt_receive(&rx, std::min(until_ns - now, kQuietGraceNs));
    if (r == CanRxResult::kFrame) {
      ++st->frames;
      m->hrt_on_frame(rx.frame, clock->hrt_now_ns());
      m->hrt_poll(clock->hrt_now_ns(), false);
    } else {
      if (r == CanRxResult::kError) ++st->rx_errors;
      m->hrt_poll(clock->hrt_now_ns(), true);
    }
  }
}

bool hrt_wait_boot(BusMaster* m, CanPort* port, Clock* clock, const LoopOptions& o,
                   const std::atomic<bool>* stop, MasterStats* st) noexcept {
  const int64_t until = clock->hrt_now_ns() + o.boot_timeout_ns;
  const int64_t drained_from = clock->hrt_now_ns() + kQuietGraceNs;
  while (!stop->load(std::memory_order_relaxed) && clock->hrt_now_ns() < until) {
    hrt_receive_until(
        m, port, clock, std::min(until, clock->hrt_now_ns() + 100'000'000), drained_from,
        [&] { return m->hrt_all_booted(); }, st);
    if (m->hrt_all_booted()) return true;
  }
  return m->hrt_all_booted();
}

}  // namespace

LoopEnd hrt_run_lockstep_master(BusMaster* m, CanPort* port, Clock* clock, const LoopOptions& o,
                                const std::atomic<bool>* stop, MasterStats* st) noexcept {
  if (!hrt_wait_boot(m, port, clock, o, stop, st)) {
    return stop->load() ? LoopEnd::kStopped : LoopEnd::kBootTimeout;
  }
  m->hrt_poll(clock->hrt_now_ns(), false);  // -> starting
  for (uint64_t k = 0; o.cycles == 0 || k < o.cycles; ++k) {
    if (stop->load(std::memory_order_relaxed)) return LoopEnd::kStopped;
    const uint32_t cycle = static_cast<uint32_t>(k);
    m->hrt_open_cycle(cycle);
    hrt_send_sync(port, cycle, m, st);
    const int64_t sent = clock->hrt_now_ns();
    hrt_receive_until(
        m, port, clock, sent + o.lockstep_timeout_ns, sent + kQuietGraceNs,
        [&] { return m->hrt_all_commands() || stop->load(std::memory_order_relaxed); }, st);
    if (!m->hrt_all_commands() && !stop->load()) ++st->lockstep_timeouts;
    // The start sequence holds the next SYNC: every node starts between
    // this cycle's COMMANDs and the next SYNC, as in-process.
    const int64_t starting = clock->hrt_now_ns();
    while (m->phase() == Phase::kStarting && !stop->load(std::memory_order_relaxed)) {
      const int64_t slice = clock->hrt_now_ns() + 20'000'000;
      hrt_receive_until(
          m, port, clock, slice, starting + kQuietGraceNs,
          [&] { return m->phase() != Phase::kStarting; }, st);
      // A node that has not answered any SYNC yet needs the next one.
      bool waiting_for_answer = false;
      for (int i = 1; i <= m->options().nodes; ++i) {
        const NodeState& n = m->node(i);
        if (!n.start_sent && !n.answered && n.nmt != NmtState::kOperational) {
          waiting_for_answer = true;
          break;
        }
      }
      if (waiting_for_answer) break;
    }
  }
  return LoopEnd::kDone;
}

LoopEnd hrt_run_realtime_master(BusMaster* m, CanPort* port, Clock* clock, const LoopOptions& o,
                                const std::atomic<bool>* stop, MasterStats* st) noexcept {
  if (!hrt_wait_boot(m, port, clock, o, stop, st)) {
    return stop->load() ? LoopEnd::kStopped : LoopEnd::kBootTimeout;
  }
  runtime::LoopStats& ls = st->loop;
  int64_t deadline = clock->hrt_now_ns() + o.period_ns;
  for (uint64_t k = 0; o.cycles == 0 || k < o.cycles; ++k) {
    if (stop->load(std::memory_order_relaxed)) return LoopEnd::kStopped;
    clock->hrt_sleep_until(deadline);
    const int64_t woke = clock->hrt_now_ns();
    ls.wake.hrt_add(woke - deadline);
    const uint32_t cycle = static_cast<uint32_t>(k);
    m->hrt_open_cycle(cycle);
    hrt_send_sync(port, cycle, m, st);
    // Drain what the last period brought (the nodes' answers to SYNC k-1).
    bool quiet = false;
    for (uint32_t i = 0; i < o.max_drain; ++i) {
      RxFrame rx;
      const CanRxResult r = port->hrt_receive(&rx, 0);
      if (r != CanRxResult::kFrame) {
        if (r == CanRxResult::kError) ++st->rx_errors;
        quiet = true;
        break;
      }
      ++st->frames;
      m->hrt_on_frame(rx.frame, clock->hrt_now_ns());
    }
    m->hrt_poll(clock->hrt_now_ns(), quiet);
    const int64_t done = clock->hrt_now_ns();
    ls.busy.hrt_add(done - woke);
    ++ls.cycles;
    deadline += o.period_ns;
    if (done > deadline) {
      // Overran into the next period: skip ahead over the missed periods
      // instead of bursting SYNCs (the counter stays one per SYNC sent).
      ++ls.overruns;
      const int64_t behind = (done - deadline) / o.period_ns + 1;
      deadline += behind * o.period_ns;
      ls.missed_cycles += static_cast<uint64_t>(behind);
    }
  }
  return LoopEnd::kDone;
}

}  // namespace mrm::master
