// SPDX-License-Identifier: Apache-2.0
// The sweep's results as one JSON document (DIR/summary.json) and the two
// renderings of it: the printed table and DIR/sweep.md. The table and the
// check (sweep_check.h) read the same JSON, so they cannot disagree.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim_bus/bench_config.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

struct SweepBench {
  std::string name;  // the file's stem: the table's bench column
  std::string path;  // as given (--configs, --family, --reference)
  sim::BenchConfig config;
  bool reference = false;
};

struct SweepRun {
  size_t bench = 0;  // index into the bench list
  std::string situation;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  double duration_s = -1;  // > 0: a rerun over the window before a baseline's fault
  sim::RunResult result;
};

struct SweepMeta {
  std::vector<std::string> situations, controllers;
  double duration_s = -1;  // < 0: each situation's own
  uint64_t seed = 0;       // 0: each situation's own
  int jobs = 1;
  double wall_s = 0;
  double settle_s = 0;
  std::map<std::string, std::string> left_out;  // members left out on purpose -> why
};

// Every figure of every run, the bench facts (path, joints, period,
// disturbance mode and gains, sensor model, substeps), the seeds, and per
// (bench, situation, joint) the baseline-sgn/ADRC ratios where both ran;
// before_fault: the reruns over the windows before a baseline's fault
// (before_fault.h), apart from the runs.
nlohmann::json sweep_summary(const std::vector<SweepBench>& benches,
                             const std::vector<SweepRun>& runs, const SweepMeta& meta,
                             const std::vector<SweepRun>& before_fault = {});

// One row per bench, situation, controller and joint; the ratio columns on
// the ADRC rows. From a summary as sweep_summary() builds it.
std::string sweep_table(const nlohmann::json& summary);
std::string sweep_markdown(const nlohmann::json& summary);

}  // namespace mrm::lab
