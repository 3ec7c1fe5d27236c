// SPDX-License-Identifier: Apache-2.0
// mrm-lab sweep: situations x controllers over a set of bench files, in
// parallel over the cores, metrics only (CSV with --series). Writes
// DIR/summary.json, DIR/sweep.md and DIR/sweep.png and prints one table;
// --check then evaluates the module family's acceptance criteria (sweep_check.h).
// mrm-lab check: the same criteria on an existing summary.json.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sweep/sweep_check.h"

namespace CLI {
class App;
}

namespace mrm::lab {

struct SweepOptions {
  std::vector<std::string> configs;  // bench files
  std::string family;                // a folder: every *.yaml bench in it
  std::string exclude_file;          // members of the family left out (member_list.h)
  std::string only_file;             // the only members of the family swept
  std::string reference;             // run with the sweep; criterion (d)'s yardstick
  std::string situation = "all", controller = "all";
  double duration_s = -1;  // < 0: each situation's own
  uint64_t seed = 0;       // 0: each situation's own
  int jobs = 0;            // 0: the number of cores
  std::string out_dir = "results/sweep";
  bool series = false, quiet = false, check = false;
  CheckOptions check_options;
  std::string summary;  // mrm-lab check: the summary.json to check
};

// Adds the `sweep` and `check` subcommands, filling *o when parsed.
struct SweepCommands {
  CLI::App* sweep = nullptr;
  CLI::App* check = nullptr;
};
SweepCommands add_sweep_commands(CLI::App* app, SweepOptions* o);

// Runs the parsed subcommand; returns the exit code (0, 1 on a FAIL or a
// failed run, 2 on bad input).
int run_sweep(const SweepOptions& o);
int run_check(const SweepOptions& o);

// The bench files of a family folder: the *.yaml with a top-level `bench`
// key (the family's description file has none), by name. quiet: the others
// are skipped without a word.
bool family_benches(const std::string& dir, bool quiet, std::vector<std::string>* out,
                    std::string* error);

}  // namespace mrm::lab
