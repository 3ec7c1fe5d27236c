// SPDX-License-Identifier: Apache-2.0
// mrm-lab's bus path: the whole bench as real processes on a CAN interface.
// Starts mrm-sim (--modules-only), one mrm-joint per joint and mrm-master
// (lock-step) on the bench's interface(s), records each bus, waits for the run,
// stops every process it started (also on failure or Ctrl-C), and leaves the
// same <situation>_<controller>.csv in the output folder as the in-process
// path, with the ESO estimate x3 taken from the joints' own telemetry.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "arm_config/key_file.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

struct BusRunSpec {
  // One interface per bus of the bench (bench file bus.buses, in order), and
  // the bus of each joint (0-based): mrm-sim and mrm-master get them all,
  // each mrm-joint its own. One bus: every joint_bus entry 0 (or empty).
  std::vector<std::string> ifaces;
  std::vector<int> joint_bus;
  std::string config_path;
  std::string situation;
  std::string controller;
  double duration_s = -1;
  uint64_t seed = 0;
  std::string out_dir;
  std::string bin_dir;  // where mrm-sim, mrm-joint and mrm-master are
  int joints = 2;
  // Passed to mrm-sim as they are (its fault injection, --inject-*:
  // tools/fault-matrix's frozen-sensor row).
  std::vector<std::string> sim_extra;
  // An authenticated bench: the master's record, from which each joint's own
  // key file is provisioned in the run's folder (owner-only, --key-file).
  const arm::KeyRecord* key_record = nullptr;
  const std::atomic<bool>* interrupted = nullptr;
};

// Fills *result from mrm-sim's metrics; false with *error on any failure.
bool run_on_bus(const BusRunSpec& spec, sim::RunResult* result, std::string* error);

}  // namespace mrm::lab
