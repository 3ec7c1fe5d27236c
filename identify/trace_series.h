// SPDX-License-Identifier: Apache-2.0
// What an identification needs from a candump trace of the joint bus, per
// joint and per SYNC cycle: the measured angle and link torque (SENSOR), the
// applied motor torque (COMMAND), and what the joint said about itself
// (STATUS drive state, EMCY faults). Only what the bus carried: nothing of
// the simulator's true state.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/protocol/codec.h"

namespace mrm::identify {

struct JointSeries {
  // Per cycle (index = SYNC counter - first counter). have_* false: no valid
  // frame of that kind answered the cycle.
  std::vector<double> q, tau_s, tau;
  std::vector<char> have_sensor, have_command;
  std::vector<char> enabled;  // the command enabled the amplifier
  // Cycles of the STATUS frames that said the drive was in identification.
  uint64_t identification_status = 0;
  // The first fault the joint reported (EMCY or STATUS), and its cycle.
  FaultCode fault = FaultCode::kNone;
  uint64_t fault_cycle = 0;
};

struct TraceSeries {
  bool ok = true;
  std::string error;
  double period_s = 1e-3;
  uint64_t cycles = 0;
  std::vector<JointSeries> joints;
};

// Reads a whole candump log of a bus with `joints` nodes (1..joints).
TraceSeries read_series(std::string_view log_text, int joints, double period_s);

}  // namespace mrm::identify
