// metrics.json and the printed table of a set of runs: one place, so mrm-lab
// (in-process and over a bus) and mrm-sim write the same thing.
#pragma once

#include <string>
#include <vector>

#include "sim_bus/bench_config.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

struct RunContext {  // logged with every run (control-law.md: h, w0, seeds, mode)
  std::string bus = "inproc";
  const sim::BenchConfig* bench = nullptr;
};

// Writes DIR/metrics.json atomically (tmp + rename). False with *error set.
bool write_metrics_json(const std::string& path, const std::vector<sim::RunResult>& runs,
                        const RunContext& ctx, std::string* error);
// A fixed-width table, one row per run and joint.
std::string metrics_table(const std::vector<sim::RunResult>& runs);

}  // namespace mrm::lab
