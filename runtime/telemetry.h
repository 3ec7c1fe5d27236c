// SPDX-License-Identifier: Apache-2.0
// Telemetry of one joint process: the loop pushes one sample per cycle into a
// lock-free ring (never waits); a logger thread writes them as CSV, so no file
// I/O ever happens on the real-time path. Dropped samples are counted.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "firmware/module/joint_module.h"
#include "firmware/util/spsc_ring.h"

namespace mrm::runtime {

struct TelemetrySample {
  uint32_t cycle;
  double t, q, tau_f, tau_cmd, x1, x2, x3, s;
  uint8_t state, fault;
  uint64_t held_cycles;  // the module's running count of cycles on held data
  uint64_t loop_cycle;   // real-time mode: the loop's period index, skipped periods included (0 in
                         // lock-step)
};

// HARD-REAL-TIME: fills a sample from the module, no allocation.
TelemetrySample hrt_make_sample(const module::JointModule& m, uint64_t loop_cycle = 0) noexcept;

class TelemetryLogger {
 public:
  using Ring = SpscRing<TelemetrySample, 1 << 14>;
  // Starts the logger thread writing `path` (".tmp" until stop()).
  bool start(const std::string& path, std::string* error);
  // HARD-REAL-TIME.
  void hrt_push(const TelemetrySample& s) noexcept { ring_.hrt_push(s); }
  // Drains, closes and renames into place.
  bool stop(std::string* error);
  uint64_t dropped() const noexcept { return ring_.dropped(); }
  uint64_t written() const noexcept { return written_; }
  bool running() const noexcept { return f_ != nullptr; }

 private:
  void run();
  Ring ring_;
  std::FILE* f_ = nullptr;
  std::string path_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  uint64_t written_ = 0;
};

}  // namespace mrm::runtime
