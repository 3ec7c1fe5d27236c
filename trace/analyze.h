// SPDX-License-Identifier: Apache-2.0
// A bench trace (SYNC / SENSOR / COMMAND frames) turned back into the time
// series and metrics of mrm-lab. Unlike mrm-lab, which sees the simulator's
// TRUE states, a trace holds what the bus carried: the MEASURED encoder
// position (quantized to 7.7e-6 rad), the measured joint torque, and the
// commanded torque. Velocity is the backward difference of the measured
// position; the desired trajectory is sim::joint_trajectory at t = SYNC
// counter x period, exactly what the firmware tracked.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim_bus/bench_config.h"
#include "sim_bus/metrics.h"

namespace mrm::trace {

struct AnalyzeSpec {
  const sim::BenchConfig* bench = nullptr;
  const sim::Situation* situation = nullptr;
  uint64_t seed = 0;      // for the event windows (0: the situation's)
  double settle_s = 5.0;  // metrics from t >= settle_s (as mrm-lab)
  std::string csv_path;   // per-cycle time series, "" = none
};

struct JointCounts {
  uint64_t sensor = 0, command = 0;
  uint64_t missing_sensor = 0, missing_command = 0;  // cycles without a valid one
  uint64_t invalid = 0;                              // frames the codec rejected
};

struct AnalyzeResult {
  bool ok = true;
  std::string error;
  uint64_t cycles = 0;
  double t_first = 0.0, t_last = 0.0;  // bench time of the first / last SYNC
  std::vector<JointCounts> counts;
  std::vector<sim::JointMetrics> metrics;
};

AnalyzeResult analyze(std::string_view log_text, const AnalyzeSpec& spec);

}  // namespace mrm::trace
