// SPDX-License-Identifier: Apache-2.0
#include "runtime/realtime_loop.h"

#include "firmware/protocol/codec.h"

namespace mrm::runtime {

namespace {
uint32_t hrt_to_us_sat(int64_t ns) noexcept {
  if (ns <= 0) return 0;
  const int64_t us = (ns + 999) / 1000;
  return us > 0xFFFFFFFF ? 0xFFFFFFFFu : static_cast<uint32_t>(us);
}
}  // namespace

RealtimeLoop::RealtimeLoop(CanPort* bus, Clock* clock, const RealtimeLoopOptions& options,
                           TelemetryLogger* telemetry) noexcept
    : bus_(bus), clock_(clock), opt_(options), telemetry_(telemetry) {}

// HARD-REAL-TIME.
void RealtimeLoop::hrt_push_telemetry(const module::JointModule& m) noexcept {
  const uint64_t c = m.counters().cycles;
  // The period index of the joint's clock: periods run plus periods skipped.
  if (telemetry_ && c != logged_cycles_)
    telemetry_->hrt_push(hrt_make_sample(m, stats_.cycles + stats_.missed_cycles));
  logged_cycles_ = c;
}

// HARD-REAL-TIME. Non-blocking drain, one system call per period while fewer than a
// burst are queued; a module cycle closed by a later SYNC (held data) is logged as it
// happens.
void RealtimeLoop::hrt_read_stage(module::JointModule* m, int64_t now) noexcept {
  constexpr uint32_t kBurst = 16;
  got_sync_ = false;
  for (uint32_t taken = 0; taken < opt_.max_drain;) {
    RxFrame rx[kBurst];
    const uint32_t want = opt_.max_drain - taken < kBurst ? opt_.max_drain - taken : kBurst;
    size_t got = 0;
    const CanRxResult r = bus_->hrt_receive_burst(rx, want, &got, 0);
    if (r != CanRxResult::kFrame) {
      if (r == CanRxResult::kError) ++stats_.rx_errors;
      break;
    }
    for (size_t i = 0; i < got; ++i) {
      ++stats_.frames;
      if (!(rx[i].frame.flags & CanFrame::kFlagError) &&
          classify(rx[i].frame.id).type == MessageType::kSync) {
        got_sync_ = true;
        seen_sync_ = true;
        sync_lost_ = false;
        last_sync_ns_ = now;
      }
      m->hrt_handle_frame(rx[i].frame);
      hrt_push_telemetry(*m);
      m->hrt_on_bus_state(bus_->hrt_bus_state());  // decoded from the controller's error frames
      // A backlog of SYNCs closes one cycle each: keep the buffer from filling.
      if (tx_.pending() + 8 > TxBuffer::kCapacity) stats_.tx_failures += tx_.hrt_flush(bus_);
    }
    taken += static_cast<uint32_t>(got);
    if (got < want) break;  // the queue was empty when read: the rest comes next period
  }
}

// HARD-REAL-TIME.
void RealtimeLoop::hrt_compute_stage(module::JointModule* m, int64_t now) noexcept {
  if (seen_sync_ && !got_sync_) {
    const int64_t since = now - last_sync_ns_;
    if (static_cast<double>(since) >= opt_.local_tick_after_periods * opt_.period_ns) {
      m->hrt_local_tick();  // runs a still-open cycle first (held data)
      ++stats_.local_ticks;
      hrt_push_telemetry(*m);
    }
    if (!sync_lost_ && since >= opt_.sync_timeout_ns) {
      m->hrt_on_sync_timeout();
      sync_lost_ = true;
      ++stats_.sync_timeouts;
    }
  }
  // The sensor supervision counts this period of the joint's clock unless a
  // fresh sample came in it: before the cycle runs, so that a fault latched
  // here already makes this period's command torque off.
  if (seen_sync_) m->hrt_supervise_period();
  // A cycle whose SYNC came this period but whose sample has not (yet) is
  // left open for one period: the next SYNC, or the next period, closes it on
  // held data. A cycle opened earlier, or by hrt_local_tick(), runs now.
  if (m->cycle_ready() || (m->cycle_pending() && !got_sync_)) {
    m->hrt_run_cycle();
    hrt_push_telemetry(*m);
  }
  if (!seen_sync_ && now - last_idle_heartbeat_ns_ >= opt_.idle_heartbeat_ns) {
    m->hrt_idle_heartbeat();
    last_idle_heartbeat_ns_ = now;
  }
  if (++timing_phase_ >= opt_.timing_every_cycles) {
    timing_phase_ = 0;
    m->hrt_set_timing(stats_.wake.hrt_percentile_us(0.99), hrt_to_us_sat(stats_.wake.max_ns),
                      hrt_to_us_sat(stats_.compute.max_ns));
  }
}

// HARD-REAL-TIME.
void RealtimeLoop::hrt_run(module::JointModule* m, const std::atomic<bool>* stop) noexcept {
  const int64_t period = opt_.period_ns;
  int64_t next = clock_->hrt_now_ns() + period;
  last_idle_heartbeat_ns_ = next - opt_.idle_heartbeat_ns;  // first period: at once
  tx_.hrt_flush(bus_);                                      // boot frames queued before the loop
  m->hrt_supervise_by_period();  // the supervision counts this loop's periods
  while (!stop->load(std::memory_order_relaxed)) {
    if (opt_.max_cycles && stats_.cycles >= opt_.max_cycles) break;
    clock_->hrt_sleep_until(next);
    const int64_t t_wake = clock_->hrt_now_ns();
    stats_.wake.hrt_add(t_wake - next);
    hrt_read_stage(m, t_wake);
    const int64_t t_read = clock_->hrt_now_ns();
    hrt_compute_stage(m, t_wake);
    const int64_t t_compute = clock_->hrt_now_ns();
    stats_.tx_failures += tx_.hrt_flush(bus_);
    const int64_t t_write = clock_->hrt_now_ns();
    stats_.read.hrt_add(t_read - t_wake);
    stats_.compute.hrt_add(t_compute - t_read);
    stats_.write.hrt_add(t_write - t_compute);
    stats_.busy.hrt_add(t_write - t_wake);
    ++stats_.cycles;
    next += period;
    if (t_write >= next) {
      // Behind: count the periods that cannot be run on time and skip them.
      const int64_t missed = (t_write - next) / period + 1;
      next += missed * period;
      ++stats_.overruns;
      stats_.missed_cycles += static_cast<uint64_t>(missed);
      // Periods of the joint's clock that nobody looked at: supervision counts them.
      m->hrt_on_missed_periods(static_cast<uint32_t>(missed > 0xFFFFFFFF ? 0xFFFFFFFF : missed));
      hrt_push_telemetry(*m);
      overruns_.store(stats_.overruns, std::memory_order_relaxed);
      missed_.store(stats_.missed_cycles, std::memory_order_relaxed);
    }
    if (snapshot_requested_.load(std::memory_order_acquire)) {
      snapshot_requested_.store(false, std::memory_order_relaxed);
      snapshots_.hrt_push(stats_);
    }
  }
}

}  // namespace mrm::runtime
