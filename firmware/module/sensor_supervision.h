// SPDX-License-Identifier: Apache-2.0
// The sensor supervision of one joint: the cycles in a row without a fresh
// valid sample, and the fault they latch when they reach N
// (safety.sensor_fault_cycles). What counts toward N:
//  - lock-step mode: a cycle run on held data (no valid sample for it);
//  - real-time mode: each period of the joint's clock in which no fresh valid
//    sample came, once (JointModule::hrt_supervise_period: the joint looked);
//  - real-time mode: periods the loop skipped (overruns: the joint did not look).
// A streak made of skipped periods only is the loop's fault (kTimingOverrun);
// a streak that holds a looked-at period is the sensor's: kSensorInvalid when
// an invalid frame for this joint arrived in the cycle, else kSensorTimeout.
// A fresh valid sample ends the streak.
//
// The caller decides whether a fault may latch now (operational, no fault
// latched yet); the supervision only counts and names it. Transitions are
// tested one by one in tests/firmware/module/state_machines_test.cc.
//
// HARD-REAL-TIME: every method (no heap, no locks, no I/O).
#pragma once

#include <cstdint>

#include "firmware/protocol/enums.h"

namespace mrm::module {

class SensorSupervision {
 public:
  explicit SensorSupervision(uint32_t fault_cycles) noexcept : fault_cycles_(fault_cycles) {}

  // A new cycle opened: nothing invalid seen in it yet.
  void on_cycle_opened() noexcept { invalid_seen_ = false; }
  // An invalid frame for this joint arrived (CRC, length, field, alive counter).
  void on_invalid_frame() noexcept { invalid_seen_ = true; }
  // The cycle ran with a fresh valid sample: the streak ends.
  void on_fresh_cycle() noexcept {
    streak_ = 0;
    streak_looked_ = false;
  }
  // A cycle ran on held data (lock-step), or a period passed without a fresh
  // sample (real-time): one looked-at period.
  // Returns the fault to latch, or kNone while the streak is below N.
  FaultCode on_held_period() noexcept {
    ++streak_;
    streak_looked_ = true;
    return streak_ >= fault_cycles_ ? sensor_fault() : FaultCode::kNone;
  }
  // The loop skipped n periods (real-time overruns).
  FaultCode on_skipped_periods(uint32_t n) noexcept {
    streak_ += n;
    if (streak_ < fault_cycles_) return FaultCode::kNone;
    return streak_looked_ ? sensor_fault() : FaultCode::kTimingOverrun;
  }
  // Pre-operational again (boot, reset, NMT enter pre-operational).
  void on_pre_operational() noexcept { streak_ = 0; }

  // The periods counted in the current streak (the EMCY's detail).
  uint32_t streak() const noexcept { return streak_; }

 private:
  FaultCode sensor_fault() const noexcept {
    return invalid_seen_ ? FaultCode::kSensorInvalid : FaultCode::kSensorTimeout;
  }

  uint32_t fault_cycles_;
  uint32_t streak_ = 0;         // consecutive periods without a fresh valid sample
  bool streak_looked_ = false;  // one of them was a period the joint looked at
  bool invalid_seen_ = false;   // an invalid frame for us arrived this cycle
};

}  // namespace mrm::module
