// SPDX-License-Identifier: Apache-2.0
#include "runtime/lockstep_driver.h"

#include <algorithm>

#include "firmware/protocol/codec.h"

namespace mrm::runtime {

namespace {
constexpr size_t kReceiveBurst = 16;  // frames taken per wake-up at most
}  // namespace

// HARD-REAL-TIME loop body: receive, handle, run, send. No allocation.
DriverStats hrt_run_lockstep(module::JointModule* m, CanPort* port, Clock* clock,
                             const module::SafetyParams& safety, TelemetryLogger* telemetry,
                             const std::atomic<bool>* stop) {
  DriverStats st;
  const int64_t deadline_ns = static_cast<int64_t>(safety.sensor_deadline_s * 1e9);
  const int64_t sync_timeout_ns = static_cast<int64_t>(safety.sync_timeout_s * 1e9);
  // One clock read per wake-up, after the frames are handled: on user-mode Linux
  // clock_gettime is a system call (~30-300 us), and a read between a sensor frame and its
  // COMMAND, or after a SYNC before the next wait, would delay the answer by that much.
  int64_t now = clock->hrt_now_ns();
  int64_t last_sync = now;
  bool sync_lost_reported = false;
  bool seen_sync = false;
  int64_t last_heartbeat = last_sync;
  auto hrt_run_and_log = [&] {
    m->hrt_run_cycle();
    if (telemetry) telemetry->hrt_push(hrt_make_sample(*m));
  };
  while (!stop->load(std::memory_order_relaxed)) {
    // `now` was read after the last wake-up's frames; only this loop's own code ran since.
    int64_t wait = std::max<int64_t>(0, last_sync + sync_timeout_ns - now);
    if (m->cycle_pending())
      wait = std::min(wait, std::max<int64_t>(0, last_sync + deadline_ns - now));
    wait = std::min<int64_t>(wait, 100'000'000);  // wake at least every 100 ms to see *stop
    // One system call per wake-up: the frames queued together (a SYNC and its sensor
    // frame, typically) come in one burst and are handled one by one, as if read singly.
    RxFrame rx[kReceiveBurst];
    size_t got = 0;
    const CanRxResult r = port->hrt_receive_burst(rx, kReceiveBurst, &got, wait);
    if (r == CanRxResult::kError) ++st.rx_errors;
    bool got_sync = false;
    for (size_t i = 0; i < got; ++i) {
      ++st.frames;
      const CanFrame& frame = rx[i].frame;
      const bool is_sync =
          classify(frame.id).type == MessageType::kSync && !(frame.flags & CanFrame::kFlagError);
      if (is_sync) {
        // A pending cycle is closed by the module itself (held data) on SYNC.
        const bool was_pending = m->cycle_pending();
        m->hrt_handle_frame(frame);
        if (was_pending && telemetry) telemetry->hrt_push(hrt_make_sample(*m));
        got_sync = true;
        seen_sync = true;
        sync_lost_reported = false;
      } else {
        m->hrt_handle_frame(frame);
      }
      if (m->cycle_ready()) hrt_run_and_log();
      m->hrt_on_bus_state(port->hrt_bus_state());  // decoded from the controller's error frames
    }
    if (got == 0) m->hrt_on_bus_state(port->hrt_bus_state());
    // After every wake-up, frames or not: the deadline and SYNC-timeout checks must run
    // even while other frames keep arriving (a babbling sender).
    now = clock->hrt_now_ns();
    if (got_sync) last_sync = now;  // the frames of a burst were queued together
    if (!seen_sync && now - last_heartbeat >= 100'000'000) {
      m->hrt_idle_heartbeat();
      last_heartbeat = now;
    }
    if (m->cycle_pending() && now - last_sync >= deadline_ns) hrt_run_and_log();
    if (seen_sync && !sync_lost_reported && now - last_sync >= sync_timeout_ns) {
      m->hrt_on_sync_timeout();
      sync_lost_reported = true;
    }
  }
  return st;
}

}  // namespace mrm::runtime
