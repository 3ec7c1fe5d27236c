// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_run.h"

#include <sys/wait.h>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "lab/bus_compare.h"
#include "lab/bus_processes.h"
#include "lab/bus_results.h"
#include "lab/bus_run_files.h"
#include "lab/child_process.h"

namespace mrm::lab {

namespace {

namespace fs = std::filesystem;

bool valid(const BusRunSpec& spec, std::string* error) {
  if (spec.ifaces.empty() ||
      (!spec.joint_bus.empty() && spec.joint_bus.size() != static_cast<size_t>(spec.joints))) {
    *error = "no interface for every joint";
    return false;
  }
  for (int b : spec.joint_bus) {
    if (b < 0 || static_cast<size_t>(b) >= spec.ifaces.size()) {
      *error = "a joint on a bus with no interface";
      return false;
    }
  }
  return true;
}

// Starts every process and waits for the run; *sim_status: mrm-sim's.
bool run_processes(const BusRunSpec& spec, const BusRunFiles& files, int* sim_status,
                   sim::RunResult* result, std::string* error) {
  BusProcesses p;
  return start_recorders(spec, files, &p, error) && start_modules(spec, files, &p, error) &&
         start_joints(spec, files, &p, error) && start_master(spec, files, &p, error) &&
         wait_for_run(spec, files, &p, sim_status, &result->warnings, error);
}

// Reads back what the processes left: the CSV with the joints' x3, the metrics
// and every process's counters, and the recordings.
bool collect(const BusRunSpec& spec, const BusRunFiles& files, int sim_status,
             sim::RunResult* result, std::string* error) {
  if (!WIFEXITED(sim_status) || WEXITSTATUS(sim_status) != 0) {
    *error = "mrm-sim failed (status " + std::to_string(WEXITSTATUS(sim_status)) +
             "):" + tail(files.work + "/sim.log");
    return false;
  }
  std::vector<std::string> joint_logs;
  for (int i = 1; i <= spec.joints; ++i) joint_logs.push_back(files.joint_telemetry(i));
  if (!merge_x3(files.work + "/" + files.tag + ".csv", joint_logs,
                spec.out_dir + "/" + files.tag + ".csv", &result->warnings, error)) {
    return false;
  }
  if (!read_sim_metrics(spec, files, result, error)) return false;
  take_process_stats(spec, files, result);
  check_recordings(spec, files, result);
  return true;
}

// The work folder goes when nothing was warned; else it stays, the evidence.
// The bus recordings stay either way, beside the CSV (<tag>_bus.log, ...):
// the run's own record, for mrm-trace (decode, export --mcap).
void report(const BusRunSpec& spec, const BusRunFiles& files, sim::RunResult* result) {
  std::error_code ec;
  if (result->warnings.empty()) {
    for (size_t b = 0; b < files.bus_logs.size(); ++b) {
      const std::string kept = spec.out_dir + "/" + files.tag + "_bus" +
                               (b ? std::to_string(b + 1) : std::string()) + ".log";
      if (fs::exists(files.bus_logs[b])) fs::rename(files.bus_logs[b], kept, ec);
    }
    fs::remove_all(files.work, ec);
  } else {
    result->warnings.push_back("kept " + files.work);
  }
}

bool run_on_bus_unguarded(const BusRunSpec& spec, sim::RunResult* result, std::string* error) {
  if (!valid(spec, error)) return false;
  const BusRunFiles files = bus_run_files(spec);
  std::error_code ec;
  fs::remove_all(files.work, ec);
  fs::create_directories(files.work, ec);
  int sim_status = -1;
  if (!run_processes(spec, files, &sim_status, result, error) ||
      !collect(spec, files, sim_status, result, error)) {
    return false;
  }
  compare_with_in_process(spec, files, result);
  report(spec, files, result);
  return true;
}

}  // namespace

bool run_on_bus(const BusRunSpec& spec, sim::RunResult* result, std::string* error) {
  // Malformed telemetry or metrics from a child must end in a message, not a crash.
  try {
    return run_on_bus_unguarded(spec, result, error);
  } catch (const std::exception& e) {
    *error = std::string("unreadable output of the bus run: ") + e.what();
    return false;
  }
}

}  // namespace mrm::lab
