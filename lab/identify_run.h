// SPDX-License-Identifier: Apache-2.0
// `mrm-lab identify`: the identification run on the in-process bench. Every
// joint module (the firmware under test) is told to enter its identification
// mode (NMT enter_identification, firmware/module/identification_mode.h) and
// runs the excitation inside the user's limits; every frame of the bus is
// recorded in candump format for `mrm-trace identify`. The bench's
// controller estimates are not used (the identification controller needs
// only the declared rotor and gear).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "firmware/module/identification_params.h"
#include "master/identification_run.h"
#include "sim_bus/bench_config.h"

namespace mrm::lab {

struct IdentifyRunSpec {
  const sim::BenchConfig* bench = nullptr;
  module::IdentificationParams limits;
  uint64_t seed = 1;
  std::string trace_path;  // written as PATH.tmp, then renamed
  // Called about once a simulated second: time, duration, joints still
  // identifying.
  std::function<void(double t, double duration, int identifying)> progress;
};

using master::IdentifyRunResult;
using master::JointOutcome;

// The plan's length for these limits (the same on every joint).
double identification_duration(const sim::BenchConfig& bench,
                               const module::IdentificationParams& limits);

// "" when the limits can excite the friction and the inertia, else what is
// missing (named by the flag that sets it).
std::string check_identification_limits(const sim::BenchConfig& bench,
                                        const module::IdentificationParams& limits);

IdentifyRunResult run_identification(const IdentifyRunSpec& spec);

}  // namespace mrm::lab
