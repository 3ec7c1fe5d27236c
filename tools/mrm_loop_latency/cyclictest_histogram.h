// SPDX-License-Identifier: Apache-2.0
// Reads cyclictest's histogram output (-h US, -q): lines "BUCKET COUNT" per
// microsecond (one count column per thread; the first is used), then
// "# Total:", "# Min Latencies:", "# Avg Latencies:", "# Max Latencies:",
// "# Histogram Overflows:" summaries. Fills a LatencyHistogram of the loop's
// own kind, so both are summarized by the same code.
#pragma once

#include <string>

#include "runtime/loop_stats.h"

namespace mrm::latency {

// False (and *error) when no histogram line was found.
bool parse_cyclictest_histogram(const std::string& text, runtime::LatencyHistogram* out,
                                std::string* error);

}  // namespace mrm::latency
