// SPDX-License-Identifier: Apache-2.0
// The firmware's only notion of time. hal/ provides a CLOCK_MONOTONIC clock
// (real-time mode) and a clock driven by the simulator's SYNC frames
// (lock-step mode), so the same loop runs against wall time or simulated time.
#pragma once

#include <cstdint>

namespace mrm {

class Clock {
 public:
  virtual ~Clock() = default;
  // HARD-REAL-TIME. Nanoseconds on this clock's own time base.
  virtual int64_t hrt_now_ns() noexcept = 0;
  // HARD-REAL-TIME. Sleeps until now_ns() >= deadline_ns (absolute).
  virtual void hrt_sleep_until(int64_t deadline_ns) noexcept = 0;
};

}  // namespace mrm
