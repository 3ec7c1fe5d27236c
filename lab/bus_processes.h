// SPDX-License-Identifier: Apache-2.0
// The processes of a bus run, in the order they start: a recorder per bus,
// the modules (mrm-sim --modules-only: they must hear SYNC 0), every joint
// (they boot pre-operational), then the master: it waits for every joint's
// heartbeat, paces SYNC on the COMMANDs (lock-step) and starts the joints
// after cycle 0, the moment the in-process runner does. Each start waits
// until the process says it is ready; a failure stops every process started
// so far and says why.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "lab/bus_run.h"
#include "lab/bus_run_files.h"

namespace mrm::lab {

struct BusProcesses {
  std::vector<pid_t> recorders;
  pid_t sim = -1;
  std::vector<pid_t> joints;
  pid_t master = -1;
  // Stops what still runs: the modules first, then the master, the joints and
  // the recorders.
  void stop_all();
};

bool start_recorders(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                     std::string* error);
bool start_modules(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                   std::string* error);
bool start_joints(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  std::string* error);
bool start_master(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  std::string* error);

// Waits for mrm-sim to end the run (false, every process stopped, when a
// joint or the master dies first or the run is interrupted), then for the
// master to end (a warning if it does not), stops the rest; *sim_status: the
// simulator's wait status.
bool wait_for_run(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  int* sim_status, std::vector<std::string>* warnings, std::string* error);

}  // namespace mrm::lab
