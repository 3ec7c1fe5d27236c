// SPDX-License-Identifier: Apache-2.0
#include "hal/monotonic_clock.h"

#include <errno.h>
#include <time.h>

namespace mrm {

// HARD-REAL-TIME
int64_t MonotonicClock::hrt_now_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// HARD-REAL-TIME
void MonotonicClock::hrt_sleep_until(int64_t deadline_ns) noexcept {
  if (deadline_ns <= 0) return;  // CLOCK_MONOTONIC is past zero since boot
  const timespec deadline{static_cast<time_t>(deadline_ns / 1000000000),
                          static_cast<long>(deadline_ns % 1000000000)};
  // clock_nanosleep returns the error number instead of setting errno. With TIMER_ABSTIME
  // the retry after EINTR needs no remaining-time bookkeeping.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

}  // namespace mrm
