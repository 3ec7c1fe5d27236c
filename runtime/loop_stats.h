// SPDX-License-Identifier: Apache-2.0
// Timing statistics of the real-time loop, cyclictest style: wake-up latency
// (now - deadline after clock_nanosleep TIMER_ABSTIME) in a histogram of 1 µs
// buckets with an overflow count, and min/max/mean of each stage (read,
// compute, write), ros2_control style. Plain fixed-size data: the loop updates
// it without allocating, and copies of it travel through a lock-free ring.
#pragma once

#include <cstdint>
#include <cstdio>

namespace mrm::runtime {

// HARD-REAL-TIME (add).
struct StageStats {
  int64_t min_ns = INT64_MAX;
  int64_t max_ns = 0;
  int64_t sum_ns = 0;
  uint64_t n = 0;
  void hrt_add(int64_t ns) noexcept {
    if (ns < min_ns) min_ns = ns;
    if (ns > max_ns) max_ns = ns;
    sum_ns += ns;
    ++n;
  }
  double mean_ns() const noexcept { return n ? static_cast<double>(sum_ns) / n : 0.0; }
};

// 1 µs buckets: bucket b holds latencies in [b, b+1) µs; >= kBuckets µs overflow.
struct LatencyHistogram {
  static constexpr uint32_t kBuckets = 1000;
  uint64_t buckets[kBuckets] = {};
  uint64_t overflow = 0;
  uint64_t count = 0;
  int64_t min_ns = INT64_MAX;
  int64_t max_ns = 0;
  int64_t sum_ns = 0;

  // HARD-REAL-TIME. A negative latency (woken early: cannot happen with
  // TIMER_ABSTIME, but a test clock might) counts as 0.
  void hrt_add(int64_t ns) noexcept {
    if (ns < 0) ns = 0;
    const int64_t us = ns / 1000;
    if (us < kBuckets) {
      ++buckets[us];
    } else {
      ++overflow;
    }
    ++count;
    if (ns < min_ns) min_ns = ns;
    if (ns > max_ns) max_ns = ns;
    sum_ns += ns;
  }
  // HARD-REAL-TIME (O(kBuckets)). The bucket (µs, rounded down, as
  // cyclictest's histogram) where the cumulative count first reaches
  // fraction p of the samples; in the overflow: the max, rounded up.
  uint32_t hrt_percentile_us(double p) const noexcept;
  double mean_us() const noexcept { return count ? sum_ns / 1e3 / count : 0.0; }
};

struct LoopStats {
  uint64_t cycles = 0;         // periods run
  uint64_t overruns = 0;       // cycles that ended past the next deadline
  uint64_t missed_cycles = 0;  // periods skipped ahead over (ros2_control style)
  uint64_t frames = 0;         // frames drained from the port
  uint64_t rx_errors = 0;
  uint64_t tx_failures = 0;  // frames the bus refused in the write stage
  uint64_t local_ticks = 0;  // periods without a SYNC, run on the joint's own clock
  uint64_t sync_timeouts = 0;
  LatencyHistogram wake;
  StageStats read, compute, write, busy;  // busy = read + compute + write
};

// Setup/exit time (prints): a human summary, two lines.
void print_loop_stats(const LoopStats& s, int64_t period_ns, const char* who, FILE* out);

}  // namespace mrm::runtime
