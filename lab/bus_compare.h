// SPDX-License-Identifier: Apache-2.0
// The bus run against the in-process run of the same bench (a fraction of a
// second): the two CSVs must be equal, cycle for cycle.
#pragma once

#include <string>

#include "lab/bus_run.h"
#include "lab/bus_run_files.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

// The first line where two files differ (1-based; 0: identical; -1: unreadable).
long first_difference(const std::string& a, const std::string& b);

// Runs the bench in-process and warns (into result->warnings) when the bus
// run's CSV differs from it, with the command that replays each joint.
void compare_with_in_process(const BusRunSpec& spec, const BusRunFiles& files,
                             sim::RunResult* result);

}  // namespace mrm::lab
