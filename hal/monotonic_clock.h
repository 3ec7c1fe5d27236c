// SPDX-License-Identifier: Apache-2.0
// mrm::Clock on CLOCK_MONOTONIC: the clock of real-time mode (a joint process on a real or
// virtual bus, loop paced by absolute deadlines).
#pragma once

#include <cstdint>

#include "firmware/ports/clock.h"

namespace mrm {

class MonotonicClock final : public Clock {
 public:
  // HARD-REAL-TIME. clock_gettime(CLOCK_MONOTONIC): a vDSO call, no syscall on x86-64.
  int64_t hrt_now_ns() noexcept override;
  // HARD-REAL-TIME. clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until deadline_ns,
  // resumed after signals. Absolute, so a late wake-up does not push later deadlines
  // (no drift); a deadline in the past returns at once.
  void hrt_sleep_until(int64_t deadline_ns) noexcept override;
};

}  // namespace mrm
