// SPDX-License-Identifier: Apache-2.0
#include "hal/sync_clock.h"

namespace mrm {

SyncClock::SyncClock(int64_t period_ns, int64_t start_ns) noexcept
    : period_ns_(period_ns), now_ns_(start_ns) {}

// HARD-REAL-TIME
void SyncClock::on_sync() noexcept {
  now_ns_.fetch_add(period_ns_, std::memory_order_release);
  syncs_.fetch_add(1, std::memory_order_relaxed);
}

// HARD-REAL-TIME
void SyncClock::set_time_ns(int64_t t_ns) noexcept {
  now_ns_.store(t_ns, std::memory_order_release);
}

// HARD-REAL-TIME
int64_t SyncClock::hrt_now_ns() noexcept { return now_ns_.load(std::memory_order_acquire); }

// HARD-REAL-TIME
void SyncClock::hrt_sleep_until(int64_t deadline_ns) noexcept {
  if (deadline_ns > now_ns_.load(std::memory_order_acquire)) {
    early_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace mrm
