// SPDX-License-Identifier: Apache-2.0
// mrm-lab loss: the in-process bench under seeded random frame loss
// (sim_bus/frame_loss.h), one run per seed, against the clean run. Prints,
// per seed and joint, the frames lost and the tracking over a window (max |e|
// and rms e, as tools/fault-matrix computes them from its CSV: by default the
// whole run), each as a ratio to the clean run's; then per joint the spread
// of the ratios over the seeds. What takes user-mode Linux minutes a row
// takes a fraction of a second here, so a rate is measured over many seeds.
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace mrm::lab {

struct LossOptions {
  std::string config, situation = "sadness", controller = "adrc";
  double duration_s = 1.0;
  double rate = 0.01;                            // loss probability of each chosen kind
  std::string kinds = "sync,sensor,command";     // which frames may be lost
  uint64_t first_seed = 1, seeds = 20;           // loss seeds first_seed .. first_seed+seeds-1
  uint32_t from_cycle = 20;                      // as the matrix's netem rows
  double window_from_s = 0.0, window_to_s = -1;  // tracking window (< 0: to the end)
  uint64_t plant_seed = 0;                       // 0: the situation's
  bool per_seed = true;                          // print every seed's row
};

CLI::App* add_loss_command(CLI::App* app, LossOptions* o);
// 0, 1 when a run failed, 2 on bad input.
int run_loss(const LossOptions& o);

}  // namespace mrm::lab
