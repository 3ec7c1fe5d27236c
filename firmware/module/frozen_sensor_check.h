// A sensor frozen with a valid alive counter: the sensor board keeps sending
// frames that pass every E2E check (CRC, alive counter, Cycle byte) while the
// reading in them no longer changes (a hung ADC, a stale DMA buffer, a
// sensor board whose firmware copies its last sample). The alive counter
// proves the board's loop runs, not that its sensor does.
//
// The rule: the joint torque's raw reading (wire counts, 1 mNm) bit-identical
// in N valid samples in a row (safety.frozen_sensor_cycles; 0 = off) latches
// kSensorFrozen. The torque, not the encoder: a joint standing still reads
// the same encoder count for ever (an encoder has no noise), but a strain
// gauge bridge behind an ADC always has noise of some counts (thermal noise of
// the bridge and amplifier), and the simulated sensor's is 0.01 Nm, 10 counts
// (sim_bus/sensors.h). The chance that a live sensor with Gaussian noise of
// sigma counts reads one value N times in a row is about p0^N, p0 the largest
// share of one count: sigma = 10 counts, p0 = 0.04, N = 50: 1e-70 per cycle;
// even at sigma = 1 count (p0 = 0.38) 1e-21 per cycle, once in 10^10 years at
// 1 kHz. A sensor quieter than about half a count would trip it: then N must
// grow or the rule go off (documented with the parameter). A reading at the
// range's end (+-32767 counts: the wire's saturation, a sensor overloaded) is
// constant for a physical reason and does not count: a heavy arm pressing the
// sensor past its range is no frozen sensor (the limits see it otherwise).
//
// The samples between (held cycles, lost frames) do not break a run: a frozen
// sensor behind a lossy bus is still frozen.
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
