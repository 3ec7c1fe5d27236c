// SPDX-License-Identifier: Apache-2.0
#include "hal/monotonic_clock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/time.h>
#include <time.h>

namespace mrm {
namespace {

constexpr int64_t kMs = 1000000;

int64_t raw_monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

TEST(MonotonicClock, IsClockMonotonic) {
  MonotonicClock clock;
  const int64_t a = raw_monotonic_ns();
  const int64_t b = clock.hrt_now_ns();
  const int64_t c = raw_monotonic_ns();
  EXPECT_LE(a, b);
  EXPECT_LE(b, c);
}

TEST(MonotonicClock, SleepUntilReachesTheDeadline) {
  MonotonicClock clock;
  const int64_t deadline = clock.hrt_now_ns() + 20 * kMs;
  clock.hrt_sleep_until(deadline);  // the call under test
  EXPECT_GE(clock.hrt_now_ns(), deadline);
}

TEST(MonotonicClock, SleepUntilIsAbsoluteNotRelative) {
  MonotonicClock clock;
  const int64_t t0 = clock.hrt_now_ns();
  // Spend 40 ms before sleeping to t0 + 60 ms: an absolute sleep ends near t0 + 60 ms,
  // a relative one (60 ms from the call) near t0 + 100 ms.
  while (clock.hrt_now_ns() < t0 + 40 * kMs) {
  }
  clock.hrt_sleep_until(t0 + 60 * kMs);  // the call under test
  const int64_t end = clock.hrt_now_ns();
  EXPECT_GE(end, t0 + 60 * kMs);
  EXPECT_LT(end, t0 + 95 * kMs) << "slept relative to the call, not to the deadline";
}

TEST(MonotonicClock, DeadlineInThePastReturnsAtOnce) {
  MonotonicClock clock;
  const int64_t t0 = clock.hrt_now_ns();
  clock.hrt_sleep_until(t0 - 1000 * kMs);  // the calls under test
  clock.hrt_sleep_until(0);
  clock.hrt_sleep_until(-5);
  EXPECT_LT(clock.hrt_now_ns() - t0, 20 * kMs);
}

void on_alarm(int) {}

TEST(MonotonicClock, SignalsDoNotCutTheSleepShort) {
  struct sigaction sa {};
  sa.sa_handler = on_alarm;  // no SA_RESTART: clock_nanosleep returns EINTR
  struct sigaction old {};
  ASSERT_EQ(sigaction(SIGALRM, &sa, &old), 0);
  itimerval timer{};
  timer.it_value.tv_usec = 5000;  // first signal after 5 ms, then every 5 ms
  timer.it_interval.tv_usec = 5000;
  ASSERT_EQ(setitimer(ITIMER_REAL, &timer, nullptr), 0);

  MonotonicClock clock;
  const int64_t deadline = clock.hrt_now_ns() + 40 * kMs;
  clock.hrt_sleep_until(deadline);  // the call under test
  const int64_t end = clock.hrt_now_ns();

  itimerval off{};
  setitimer(ITIMER_REAL, &off, nullptr);
  sigaction(SIGALRM, &old, nullptr);
  EXPECT_GE(end, deadline);
}

}  // namespace
}  // namespace mrm
