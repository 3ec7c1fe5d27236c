// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_loop_latency/cyclictest_histogram.h"

#include <sstream>

namespace mrm::latency {

namespace {
bool summary(const std::string& line, const char* key, long long* value) {
  const std::string k = std::string("# ") + key + ":";
  if (line.compare(0, k.size(), k) != 0) return false;
  std::istringstream in(line.substr(k.size()));
  return static_cast<bool>(in >> *value);
}
}  // namespace

bool parse_cyclictest_histogram(const std::string& text, runtime::LatencyHistogram* out,
                                std::string* error) {
  *out = runtime::LatencyHistogram{};
  std::istringstream in(text);
  std::string line;
  long long v = 0, max_us = -1, min_us = -1, overflow = 0, total = 0;
  bool any = false;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (summary(line, "Max Latencies", &v)) max_us = v;
      if (summary(line, "Min Latencies", &v)) min_us = v;
      if (summary(line, "Histogram Overflows", &v)) overflow = v;
      if (summary(line, "Total", &v)) total = v;
      continue;
    }
    std::istringstream row(line);
    long long bucket = 0, count = 0;
    if (!(row >> bucket >> count) || bucket < 0) continue;
    any = true;
    if (bucket < runtime::LatencyHistogram::kBuckets) {
      out->buckets[bucket] += static_cast<uint64_t>(count);
    } else {
      out->overflow += static_cast<uint64_t>(count);
    }
    out->count += static_cast<uint64_t>(count);
    out->sum_ns += count * (bucket * 1000 + 500);  // bucket centre: mean is approximate
  }
  if (!any) {
    *error = "no histogram lines in cyclictest's output";
    return false;
  }
  out->overflow += static_cast<uint64_t>(overflow);
  out->count += static_cast<uint64_t>(overflow);
  (void)total;
  out->max_ns = max_us >= 0 ? max_us * 1000 : 0;
  out->min_ns = min_us >= 0 ? min_us * 1000 : 0;
  return true;
}

}  // namespace mrm::latency
