// SPDX-License-Identifier: Apache-2.0
// A bench trace without a bus: the in-process lock-step bench
// (sim_bus/lockstep_runner.cc's loop: the same JointModule firmware, the same
// SimEndpoint and codec) with every frame it exchanges written as a candump
// log, in the order a single bus would carry them. Timestamps are synthetic:
// SYNC k at k x period, each further frame 10 us after the previous one, so
// no sensor deadline or SYNC timeout is ever crossed, unless asked for:
// late_sensor_cycles puts those cycles' SENSOR frames after the sensor
// deadline (every joint runs the cycle on held data first, as the lock-step
// driver of mrm-joint does, and counts the sample late), and `end` appends
// what the joint processes do after the last cycle (their SYNC-timeout
// reaction sync_timeout_s later, their exit's amplifier-off). Deterministic: the same
// config, situation, controller and seed give the same bytes, which makes it
// the source of the golden traces (tests/data/regenerate.sh).
#pragma once

#include <string>
#include <vector>

#include "firmware/control/joint_controller.h"
#include "sim_bus/bench_config.h"

namespace mrm::trace {

enum class SynthEnd : uint8_t { kNone, kExit, kSyncTimeout };

struct SynthSpec {
  const sim::BenchConfig* bench = nullptr;
  const sim::Situation* situation = nullptr;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  uint64_t seed = 0;  // 0: the situation's
  double duration_s = 1.0;
  std::string iface = "vcan0";   // written in each line
  int64_t epoch_s = 1700000000;  // timestamp of cycle 0
  std::vector<uint32_t> late_sensor_cycles;
  SynthEnd end = SynthEnd::kNone;
};

// Writes the log to path atomically; false with *error.
bool synth_trace(const SynthSpec& spec, const std::string& path, std::string* error);

}  // namespace mrm::trace
