// SPDX-License-Identifier: Apache-2.0
// One arm stepped by the project's plant (sim_bus/plant.h) and by MuJoCo
// (mujoco_peer/mujoco_arm.h) under the same motor-torque sequence, held over
// each control period: their trajectories, and the CPU time each needs per
// simulated second, measured alternately in the same process.
#pragma once

#include <string>
#include <vector>

#include "mujoco_peer/mjcf.h"
#include "sim_bus/plant_params.h"

namespace mrm::mujoco_peer {

// The open-loop torque sequence both get: joint i, period k, motor side,
// A sin(2 pi f_i t + phi_i) with f_i = 0.4 + 0.3 i Hz, phi_i = i: slow enough
// for the friction-dominated arms to follow, different on every joint.
double torque(int i, int k, double period_s, double amplitude_nm);

struct Trajectory {
  std::vector<double> q;  // period-major, n per period (after each period)
};

// Both start from rest hanging straight down (q_1 = -pi/2, the others 0: the
// stable equilibrium), so that the open-loop motion stays bounded.
//
// The plant as p says (its integrator and substeps), `periods` periods.
Trajectory plant_trajectory(const sim::PlantParams& p, double period_s, int periods,
                            double amplitude_nm);

// MuJoCo on the model of p with `options`; empty with *error when MuJoCo refuses it.
Trajectory mujoco_trajectory(const sim::PlantParams& p, const MjcfOptions& options, double period_s,
                             int periods, double amplitude_nm, std::string* error);

// The largest |q_a - q_b| over every period and joint [rad].
double max_deviation(const Trajectory& a, const Trajectory& b);

// CPU seconds (this thread) for `periods` periods, the median of `repeats`
// runs, plant and MuJoCo alternating so that both see the same machine load.
struct Cost {
  double plant_s = 0.0, mujoco_s = 0.0;
};
Cost cpu_cost(const sim::PlantParams& p, const MjcfOptions& options, double period_s, int periods,
              double amplitude_nm, int repeats);

}  // namespace mrm::mujoco_peer
