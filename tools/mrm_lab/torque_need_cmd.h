// SPDX-License-Identifier: Apache-2.0
// mrm-lab torque-need: the motor torque each joint of a bench needs for its
// situations' desired trajectories (sim_bus/torque_need.h: inverse dynamics
// with the rotors and the true friction, plus the contact's bound), against
// tau_max; with --scale, other amplitudes; with --largest, the largest factor
// on the scaled joints' amplitudes each motor can carry. Computed, not run.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace mrm::lab {

struct TorqueNeedOptions {
  std::string config;
  std::string scale;  // "J=S,..." (1-based joints): trajectory_scale S instead of the file's
  bool largest = false;
  double dt_s = 1e-3;
};

CLI::App* add_torque_need_command(CLI::App* app, TorqueNeedOptions* o);
// 0 when every motor carries its worst case, 1 when one does not, 2 on bad input.
int run_torque_need(const TorqueNeedOptions& o);

}  // namespace mrm::lab
