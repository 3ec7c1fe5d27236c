// SPDX-License-Identifier: Apache-2.0
// mrm::Clock driven by the simulator's SYNC frames, for lock-step simulation (as ArduPilot
// SITL or PX4 lockstep do): simulated time stands still between two SYNCs, so a slow host,
// a debugger or UML's timer jitter cannot make the controller miss a deadline.
//
// Intended use: the control loop does not sleep, it blocks on the CAN port.
//
//   for (;;) {
//     port.hrt_receive(&rx, kSimDeadTimeoutNs);           // wall-clock guard: simulator gone?
//     if (is_sync(rx.frame)) { clock.on_sync(); run_one_cycle(clock.hrt_now_ns()); }
//     ...
//     clock.hrt_sleep_until(next_deadline);               // no-op here; paces MonotonicClock
//   }
//
// So the same loop runs on MonotonicClock (hrt_sleep_until paces it) and on SyncClock (SYNC
// paces it). hrt_sleep_until() never blocks: time advances only through on_sync(), which the
// sleeping thread itself would have to call, so blocking would dead-lock the loop.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/ports/clock.h"

namespace mrm {

class SyncClock final : public Clock {
 public:
  // period_ns: simulated time per SYNC (the control period). start_ns: time before the
  // first SYNC.
  explicit SyncClock(int64_t period_ns, int64_t start_ns = 0) noexcept;

  // HARD-REAL-TIME. One SYNC arrived: simulated time advances by one period.
  void on_sync() noexcept;
  // HARD-REAL-TIME. For a simulator that sends its time (e.g. a CANopen TIME frame).
  void set_time_ns(int64_t t_ns) noexcept;

  // HARD-REAL-TIME. The simulated time.
  int64_t hrt_now_ns() noexcept override;
  // HARD-REAL-TIME. Returns at once, never spins. A deadline still in the future is
  // counted in early_wakeups(): in lock-step that is expected (the next SYNC ends the
  // wait); tests use the count to see that a loop does not rely on sleeping.
  void hrt_sleep_until(int64_t deadline_ns) noexcept override;

  int64_t period_ns() const noexcept { return period_ns_; }
  uint64_t sync_count() const noexcept { return syncs_.load(std::memory_order_relaxed); }
  uint64_t early_wakeups() const noexcept { return early_.load(std::memory_order_relaxed); }

 private:
  const int64_t period_ns_;
  // Atomic because the SYNC may be received on another thread than the one reading time.
  std::atomic<int64_t> now_ns_;
  std::atomic<uint64_t> syncs_{0};
  std::atomic<uint64_t> early_{0};
};

}  // namespace mrm
