// SPDX-License-Identifier: Apache-2.0
#include "runtime/loop_stats.h"

#include <cmath>

namespace mrm::runtime {

// HARD-REAL-TIME.
uint32_t LatencyHistogram::hrt_percentile_us(double p) const noexcept {
  if (count == 0) return 0;
  const double want = p * static_cast<double>(count);
  uint64_t cum = 0;
  for (uint32_t b = 0; b < kBuckets; ++b) {
    cum += buckets[b];
    if (static_cast<double>(cum) >= want) return b;
  }
  return static_cast<uint32_t>((max_ns + 999) / 1000);
}

void print_loop_stats(const LoopStats& s, int64_t period_ns, const char* who, FILE* out) {
  const auto us = [](int64_t ns) { return ns / 1e3; };
  const auto stage = [&](const char* name, const StageStats& st) {
    std::fprintf(out, " %s %.1f/%.1f/%.1f", name, st.n ? us(st.min_ns) : 0.0, st.mean_ns() / 1e3,
                 us(st.max_ns));
  };
  std::fprintf(out,
               "%s: %llu cycles at %.0f Hz, overruns=%llu missed=%llu local_ticks=%llu "
               "sync_timeouts=%llu frames=%llu rx_err=%llu tx_fail=%llu\n",
               who, (unsigned long long)s.cycles, 1e9 / static_cast<double>(period_ns),
               (unsigned long long)s.overruns, (unsigned long long)s.missed_cycles,
               (unsigned long long)s.local_ticks, (unsigned long long)s.sync_timeouts,
               (unsigned long long)s.frames, (unsigned long long)s.rx_errors,
               (unsigned long long)s.tx_failures);
  std::fprintf(out,
               "%s: wake-up latency us: min %.1f p50 %u p99 %u p99.9 %u max %.1f mean %.1f "
               "overflow(>=%u)=%llu;",
               who, s.wake.count ? us(s.wake.min_ns) : 0.0, s.wake.hrt_percentile_us(0.5),
               s.wake.hrt_percentile_us(0.99), s.wake.hrt_percentile_us(0.999), us(s.wake.max_ns),
               s.wake.mean_us(), LatencyHistogram::kBuckets, (unsigned long long)s.wake.overflow);
  std::fprintf(out, " stages us min/mean/max:");
  stage("read", s.read);
  stage("compute", s.compute);
  stage("write", s.write);
  stage("busy", s.busy);
  std::fprintf(out, "\n");
}

}  // namespace mrm::runtime
