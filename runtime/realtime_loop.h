// SPDX-License-Identifier: Apache-2.0
// The real-time mode of mrm-joint: a fixed-rate loop on the joint's own clock
// (CLOCK_MONOTONIC in production), with absolute deadlines
// (clock_nanosleep TIMER_ABSTIME, next += period) like cyclictest and
// ros2_control. Each period:
//   read:    drain the CAN port without waiting, every frame to the module
//            (the cycle index comes from the most recent SYNC: the simulator
//            is the time master);
//   compute: no SYNC for 1.5 periods -> JointModule::hrt_local_tick() (held data);
//            then the sensor supervision counts the period unless a fresh sample
//            came in it (JointModule::hrt_supervise_period); then hrt_run_cycle()
//            if the cycle has its sample, or was opened before this period (held data);
//   write:   flush the frames the module queued (TxBuffer) to the port.
// A cycle that ends past the next deadline counts an overrun and skips ahead
// over the missed periods, which the module's supervision counts
// (JointModule::hrt_on_missed_periods: N skipped in a row -> kTimingOverrun). A
// bus-off reported by the port reaches the module (hrt_on_bus_state). Wake-up latency (now -
// deadline) goes into a 1 µs histogram; each stage is timed; p99 / max wake-up and max compute
// reach STATUS page 1 through JointModule::hrt_set_timing().
//
// HARD-REAL-TIME: run() and everything it calls allocate nothing, take no
// lock and touch no file (tests/runtime/no_alloc/loop_no_alloc_test.cc proves it). Other
// threads talk to it through atomics and a lock-free ring only.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/module/joint_module.h"
#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"
#include "firmware/util/spsc_ring.h"
#include "runtime/loop_stats.h"
#include "runtime/telemetry.h"
#include "runtime/tx_buffer.h"

namespace mrm::runtime {

struct RealtimeLoopOptions {
  int64_t period_ns = 1'000'000;
  int64_t sync_timeout_ns = 500'000'000;  // no SYNC this long: hrt_on_sync_timeout()
  // No SYNC for this many periods (since the last one was read): local tick.
  // 1.5 absorbs the phase jitter between the master's clock and ours.
  double local_tick_after_periods = 1.5;
  uint32_t timing_every_cycles = 100;       // hrt_set_timing() this often
  int64_t idle_heartbeat_ns = 100'000'000;  // heartbeat before the first SYNC
  uint32_t max_drain = 64;                  // frames read per period at most
  uint64_t max_cycles = 0;                  // 0: run until *stop
};

class RealtimeLoop {
 public:
  // `bus` and `clock` must outlive the loop. Telemetry may be null.
  RealtimeLoop(CanPort* bus, Clock* clock, const RealtimeLoopOptions& options,
               TelemetryLogger* telemetry) noexcept;
  RealtimeLoop(const RealtimeLoop&) = delete;
  RealtimeLoop& operator=(const RealtimeLoop&) = delete;

  // The port to construct the JointModule with: its frames are queued and
  // leave in the write stage.
  CanPort* module_port() noexcept { return &tx_; }
  // Sends what the module queued since the loop stopped (e.g. the final
  // amplifier-off command) to the bus.
  void flush_queued(CanPort* bus) noexcept { tx_.hrt_flush(bus); }

  // HARD-REAL-TIME. The loop; returns when *stop is true (checked once a
  // period) or after options.max_cycles. `m` must have been built on
  // module_port(). Call from the thread that rt_setup() prepared.
  void hrt_run(module::JointModule* m, const std::atomic<bool>* stop) noexcept;

  // Any other thread (one consumer): ask for a copy of the statistics; the
  // loop posts it at the end of its next period; take it with take_snapshot().
  void request_snapshot() noexcept { snapshot_requested_.store(true, std::memory_order_release); }
  bool take_snapshot(LoopStats* out) noexcept { return snapshots_.hrt_pop(out); }
  // Any thread: overruns so far (for a rate-limited warning outside the loop).
  uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  uint64_t missed_cycles() const noexcept { return missed_.load(std::memory_order_relaxed); }

  // After run() returned.
  const LoopStats& stats() const noexcept { return stats_; }
  const RealtimeLoopOptions& options() const noexcept { return opt_; }

 private:
  void hrt_read_stage(module::JointModule* m, int64_t now) noexcept;
  void hrt_compute_stage(module::JointModule* m, int64_t now) noexcept;
  void hrt_push_telemetry(const module::JointModule& m) noexcept;

  CanPort* bus_;
  Clock* clock_;
  RealtimeLoopOptions opt_;
  TelemetryLogger* telemetry_;
  TxBuffer tx_;
  LoopStats stats_;
  SpscRing<LoopStats, 2> snapshots_;
  std::atomic<bool> snapshot_requested_{false};
  std::atomic<uint64_t> overruns_{0}, missed_{0};
  // Loop state.
  bool seen_sync_ = false, got_sync_ = false, sync_lost_ = false;
  int64_t last_sync_ns_ = 0, last_idle_heartbeat_ns_ = 0;
  uint64_t logged_cycles_ = 0;  // module cycles already pushed to telemetry
  uint32_t timing_phase_ = 0;
};

}  // namespace mrm::runtime
