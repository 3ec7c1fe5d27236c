// SPDX-License-Identifier: Apache-2.0
// Runs one situation with one controller kind on the whole bench inside one
// process, in lock-step: every joint's controller steps once per cycle on its
// own joint's sensor reading only (decentralized), then the plant advances.
// The fast way to run experiments; mrm-sim + mrm-joint do the same over CAN.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "firmware/control/joint_controller.h"
#include "firmware/module/joint_module.h"
#include "sim_bus/bench_config.h"
#include "sim_bus/bus_intruder.h"
#include "sim_bus/frame_loss.h"
#include "sim_bus/metrics.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::sim {

struct RunSpec {
  const BenchConfig* bench = nullptr;
  const Situation* situation = nullptr;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  uint64_t seed = 1;
  double duration_s = -1.0;  // < 0: the situation's duration
  std::string csv_path;      // empty: no time series
  // Called about every progress_every cycles with the simulated time.
  std::function<void(double t, double duration)> progress;
  uint64_t progress_every = 5000;
  // Random frame loss (experiments: mrm-lab loss); inactive by default.
  FrameLossSpec loss;
  // Called with every cycle's record (windowed metrics of experiments).
  std::function<void(const CycleRecord&)> on_record;
  // A node that hears the bus and sends its own frames (bus_intruder.h).
  BusIntruder* intruder = nullptr;
};

struct RunResult {
  std::string situation, controller;
  std::vector<JointMetrics> joints;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double realtime_factor = 0.0;  // simulated seconds per wall second, output included
  uint64_t cycles = 0;
  uint64_t seed = 0;
  double first_fault_s = -1;  // the cycle's time when a joint module first faulted (< 0: none)
  bool ok = true;
  std::string error;
  // Anything that makes the run less than faithful (a fault, a held cycle, a
  // lock-step timeout); printed and written with the metrics.
  std::vector<std::string> warnings;
  EndpointCounters endpoint;                    // the simulated amplifier's view
  FrameLossCounters lost;                       // frames the loss model lost
  std::vector<module::ModuleCounters> modules;  // each joint module's counters
  // Every count of something that should not happen on a clean lock-step run,
  // by process ("joint1", ..., "sim"): all zero in-process and on a faithful
  // bus run (bus_anomalies() fills the in-process ones; mrm-lab --bus reads the
  // processes' stats). Written to metrics.json.
  std::map<std::string, std::map<std::string, uint64_t>> anomalies;
};

// The names of every process's anomaly counters, one list each for the
// in-process runner (bus_anomalies) and mrm-lab --bus (which reads them from
// the processes' stats), so that the two metrics.json agree key for key:
// the anomaly rows of the counter tables (module_counters.h with the
// socket's, sim_bus_counters.h, master_counters.h), in their order.
const std::vector<std::string>& joint_anomaly_names();
const std::vector<std::string>& sim_anomaly_names();
const std::vector<std::string>& master_anomaly_names();

// The anomaly counters of a run from its modules' and endpoint's counters;
// the counters only a bus has (socket overflows, lock-step timeouts, lost or
// repeated SYNCs, ...) are 0.
std::map<std::string, std::map<std::string, uint64_t>> bus_anomalies(
    const std::vector<module::ModuleCounters>& modules, const EndpointCounters& endpoint);

RunResult run_lockstep(const RunSpec& spec);

}  // namespace mrm::sim
