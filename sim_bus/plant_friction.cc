// SPDX-License-Identifier: Apache-2.0
// The true friction at the rotor (Stribeck, viscous, position ripple).
#include "sim_bus/plant.h"

#include "sim_bus/plant_math.h"

namespace mrm::sim {

double Plant::friction(const TrueFriction& f, double v, double q) {
  return f.bf_nms_per_rad * v +
         (f.fc_nm + f.fs_nm * plant_math::exp(-f.ftau_s2_per_rad2 * v * v)) *
             plant_math::tanh(v / f.stiction_v_rad_s) +
         f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q);
}

double Plant::friction(const TrueFriction& f, double v, double q, double* slope) {
  const double e = plant_math::exp(-f.ftau_s2_per_rad2 * v * v);
  const double t = plant_math::tanh(v / f.stiction_v_rad_s);
  const double level = f.fc_nm + f.fs_nm * e;
  *slope = f.bf_nms_per_rad + level * (1.0 - t * t) / f.stiction_v_rad_s -
           2.0 * f.ftau_s2_per_rad2 * v * f.fs_nm * e * t;
  return f.bf_nms_per_rad * v + level * t +
         f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q);
}

}  // namespace mrm::sim
