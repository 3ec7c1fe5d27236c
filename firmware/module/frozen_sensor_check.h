// SPDX-License-Identifier: Apache-2.0
// A sensor frozen with a valid alive counter: its frames pass every E2E check
// while the reading no longer changes. The joint torque's raw reading
// bit-identical in N valid samples in a row (safety.frozen_sensor_cycles; 0 =
// off) latches kSensorFrozen: a strain gauge always has noise of some counts,
// where an encoder at rest has none. A reading at the range's end does not
// count; samples between (held cycles, lost frames) do not break a run. The
// odds of a false trip: docs/safety.md.
//
// HARD-REAL-TIME: every method (no heap, no locks, no I/O).
#pragma once

#include <cstdint>

namespace mrm::module {

class FrozenSensorCheck {
 public:
  // The range's end of the torque reading in raw counts (the wire's saturation).
  static constexpr int32_t kSaturatedCounts = 32767;

  explicit FrozenSensorCheck(uint32_t n) noexcept : n_(n) {}
  // A valid sample's raw torque reading. True when it makes the N-th identical
  // reading in a row (and on every further one while it stays).
  bool on_sample(int32_t torque_counts) noexcept {
    if (n_ == 0) return false;
    if (torque_counts >= kSaturatedCounts || torque_counts <= -kSaturatedCounts) {
      run_ = 0;  // a reading at the range's end: constant for a physical reason
      return false;
    }
    if (run_ > 0 && torque_counts == last_) {
      if (run_ < n_) ++run_;
    } else {
      last_ = torque_counts;
      run_ = 1;
    }
    return run_ >= n_;
  }
  // The sensor board restarts (NMT reset, pre-operational, a new alive sequence).
  void reset() noexcept { run_ = 0; }
  // Identical readings in the current run (the EMCY's detail).
  uint32_t run() const noexcept { return run_; }

 private:
  uint32_t n_;
  uint32_t run_ = 0;  // identical readings in a row, up to n_
  int32_t last_ = 0;
};

}  // namespace mrm::module
