// SPDX-License-Identifier: Apache-2.0
// mrm-lab interaction: the contact evaluation (interaction_eval/): every
// family member x situation x disturbance mode x seed in-process with
// randomised contacts, the joints' contact monitor and the momentum-observer
// baseline scored side by side; optionally the same runs with yielding on.
// Writes DIR/interaction.md, .csv, .gp and .png; prints the tables.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace mrm::lab {

struct InteractionOptions {
  std::string family, members = "all", situation = "all", modes = "A,B",
                      out = "results/interaction";
  double duration_s = 60.0;
  uint64_t first_seed = 1, seeds = 20, yield_seeds = 0;
  int jobs = 1;
  bool quiet = false, picture = true, check = false, rotate_situations = false;
  std::string command;  // the command line, for the report
};

CLI::App* add_interaction_command(CLI::App* app, InteractionOptions* o);
// 0 done (with --check: and the targets met); 1 a run failed (or --check: a
// target missed); 2 bad input.
int run_interaction(const InteractionOptions& o);

}  // namespace mrm::lab
