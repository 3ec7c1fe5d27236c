// SPDX-License-Identifier: Apache-2.0
#include "hal/sync_clock.h"

#include <gtest/gtest.h>

#include <chrono>

namespace mrm {
namespace {

TEST(SyncClock, TimeStandsStillBetweenSyncs) {
  SyncClock clock(1000000, 5);
  EXPECT_EQ(clock.hrt_now_ns(), 5);
  EXPECT_EQ(clock.hrt_now_ns(), 5);
  clock.on_sync();
  EXPECT_EQ(clock.hrt_now_ns(), 1000005);
  clock.on_sync();
  clock.on_sync();
  EXPECT_EQ(clock.hrt_now_ns(), 3000005);
  EXPECT_EQ(clock.sync_count(), 3u);
  EXPECT_EQ(clock.period_ns(), 1000000);
}

TEST(SyncClock, SetTimeJumps) {
  SyncClock clock(500);
  clock.set_time_ns(42000);
  EXPECT_EQ(clock.hrt_now_ns(), 42000);
  clock.on_sync();
  EXPECT_EQ(clock.hrt_now_ns(), 42500);
}

TEST(SyncClock, SleepUntilNeverBlocksAndCountsEarlyReturns) {
  SyncClock clock(1000000);
  const auto t0 = std::chrono::steady_clock::now();
  clock.hrt_sleep_until(0);  // deadline reached: not early
  EXPECT_EQ(clock.early_wakeups(), 0u);
  clock.hrt_sleep_until(int64_t{1} << 62);  // far future: must still return at once
  clock.hrt_sleep_until(1000000);
  EXPECT_EQ(clock.early_wakeups(), 2u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(100));
  EXPECT_EQ(clock.hrt_now_ns(), 0);  // sleeping does not move simulated time
  clock.on_sync();
  clock.hrt_sleep_until(1000000);
  EXPECT_EQ(clock.early_wakeups(), 2u);
}

TEST(SyncClock, UsableThroughTheClockInterface) {
  SyncClock sync(250);
  Clock& clock = sync;
  sync.on_sync();
  EXPECT_EQ(clock.hrt_now_ns(), 250);
}

}  // namespace
}  // namespace mrm
