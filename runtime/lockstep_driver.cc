#include "runtime/lockstep_driver.h"

#include <algorithm>

#include "firmware/protocol/codec.h"

namespace mrm::joint {

// HARD-REAL-TIME loop body: receive, handle, run, send. No allocation.
DriverStats run_lockstep(module::JointModule* m, CanPort* port, Clock* clock,
                         const module::SafetyParams& safety, TelemetryLogger* telemetry,
                         const std::atomic<bool>* stop) {
  DriverStats st;
  const int64_t deadline_ns = static_cast<int64_t>(safety.sensor_deadline_s * 1e9);
  const int64_t sync_timeout_ns = static_cast<int64_t>(safety.sync_timeout_s * 1e9);
  int64_t last_sync = clock->now_ns();
  bool sync_lost_reported = false;
  bool seen_sync = false;
  int64_t last_heartbeat = last_sync;
  auto run = [&] {
    m->run_cycle();
    if (telemetry) telemetry->push(make_sample(*m));
  };
  while (!stop->load(std::memory_order_relaxed)) {
    const int64_t now = clock->now_ns();
    int64_t wait = std::max<int64_t>(0, last_sync + sync_timeout_ns - now);
    if (m->cycle_pending())
      wait = std::min(wait, std::max<int64_t>(0, last_sync + deadline_ns - now));
    if (!seen_sync) wait = std::min<int64_t>(wait, 100'000'000);
    wait = std::min<int64_t>(wait, 100'000'000);  // wake at least every 100 ms to see *stop
    RxFrame rx;
    const CanRxResult r = port->receive(&rx, wait);
    if (r == CanRxResult::kFrame) {
      ++st.frames;
      const bool is_sync = classify(rx.frame.id).type == MessageType::kSync &&
                           !(rx.frame.flags & CanFrame::kFlagError);
      if (is_sync) {
        // A pending cycle is closed by the module itself (held data) on SYNC.
        const bool was_pending = m->cycle_pending();
        m->handle_frame(rx.frame);
        if (was_pending && telemetry) telemetry->push(make_sample(*m));
        last_sync = clock->now_ns();
        seen_sync = true;
        sync_lost_reported = false;
      } else {
        m->handle_frame(rx.frame);
      }
      if (m->cycle_ready()) run();
      // No `continue`: the deadline and SYNC-timeout checks below must run
      // even while other frames keep arriving (a babbling sender).
    } else if (r == CanRxResult::kError) {
      ++st.rx_errors;
    }
    m->on_bus_state(port->bus_state());  // decoded from the controller's error frames
    const int64_t t = clock->now_ns();
    if (!seen_sync && t - last_heartbeat >= 100'000'000) {
      m->idle_heartbeat();
      last_heartbeat = t;
    }
    if (m->cycle_pending() && t - last_sync >= deadline_ns) run();
    if (seen_sync && !sync_lost_reported && t - last_sync >= sync_timeout_ns) {
      m->on_sync_timeout();
      sync_lost_reported = true;
    }
  }
  return st;
}

}  // namespace mrm::joint
