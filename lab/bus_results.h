// SPDX-License-Identifier: Apache-2.0
// What a bus run leaves, read back into the run's result: the CSV with the
// joints' own ESO estimate, the simulator's metrics, every process's counters
// (anything a clean lock-step run never has is an anomaly, warned) and the
// recorders' word on their recordings.
#pragma once

#include <string>
#include <vector>

#include "lab/bus_run.h"
#include "lab/bus_run_files.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

// Replaces the x3 columns of the simulator's CSV with each joint's own ESO
// estimate (the simulator cannot know it), matched by cycle.
bool merge_x3(const std::string& sim_csv, const std::vector<std::string>& joint_logs,
              const std::string& out_csv, std::vector<std::string>* warnings, std::string* error);

// The simulator's metrics.json into *result (situation, controller, joints, run figures).
bool read_sim_metrics(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result,
                      std::string* error);

// Every process's stats file: its anomalies into result->anomalies, a warning each, and
// one for a joint that ended in a fault or a master that did not end running.
void take_process_stats(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result);

// A warning for each bus whose recording failed or lost frames.
void check_recordings(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result);

}  // namespace mrm::lab
