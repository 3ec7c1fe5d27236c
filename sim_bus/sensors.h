// SPDX-License-Identifier: Apache-2.0
// The joint module's sensors as the QPIDe board delivers them: an encoder with
// a finite resolution and a joint torque sensor with bias and white noise.
#pragma once

#include <cmath>
#include <cstdint>

#include "sim_bus/plant_params.h"
#include "sim_bus/random.h"

namespace mrm::sim {

class JointSensors {
 public:
  JointSensors(const SensorParams& p, uint64_t seed) : p_(p), rng_(seed) {}
  // Encoder: the angle rounded to the resolution (round half away from zero).
  double encoder(double q_rad) const {
    return std::round(q_rad / p_.encoder_resolution_rad) * p_.encoder_resolution_rad;
  }
  // Torque sensor: true torque + bias + N(0, sigma^2).
  double torque(double tau_nm) {
    return tau_nm + p_.torque_bias_nm + p_.torque_noise_sigma_nm * rng_.normal();
  }

 private:
  SensorParams p_;
  Random rng_;
};

}  // namespace mrm::sim
