// SPDX-License-Identifier: Apache-2.0
// metrics.json and the printed table of a set of runs: one place, so mrm-lab
// (in-process and over a bus) and mrm-sim write the same thing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim_bus/bench_config.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

struct RunContext {  // logged with every run (control-law.md: h, w0, seeds, mode)
  std::string bus = "inproc";
  const sim::BenchConfig* bench = nullptr;
};

// Writes a whole file through PATH.tmp and a rename: a reader never sees half
// of it. False with *error naming the file.
bool write_file_atomic(const std::string& path, const std::string& text, std::string* error);

// Every figure of one joint's metrics (its events included), keyed as in
// metrics.json: shared by metrics.json and the sweep's summary.json.
nlohmann::json joint_metrics_json(const sim::JointMetrics& m);

// Writes DIR/metrics.json atomically (tmp + rename). False with *error set.
bool write_metrics_json(const std::string& path, const std::vector<sim::RunResult>& runs,
                        const RunContext& ctx, std::string* error);
// A fixed-width table, one row per run and joint.
std::string metrics_table(const std::vector<sim::RunResult>& runs);

}  // namespace mrm::lab
