// SPDX-License-Identifier: Apache-2.0
// The true friction at the rotor (Stribeck, viscous, position ripple), times
// the drift's scale (plant_params.h, FrictionDrift). At scale 1 the product is
// exact: the plant of a bench without drift is the same bit for bit.
#include "sim_bus/plant.h"

#include "sim_bus/plant_math.h"

namespace mrm::sim {

double Plant::friction(const TrueFriction& f, double v, double q) {
  return f.scale * (f.bf_nms_per_rad * v +
                    (f.fc_nm + f.fs_nm * plant_math::exp(-f.ftau_s2_per_rad2 * v * v)) *
                        plant_math::tanh(v / f.stiction_v_rad_s) +
                    f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q));
}

double Plant::friction(const TrueFriction& f, double v, double q, double* slope) {
  const double e = plant_math::exp(-f.ftau_s2_per_rad2 * v * v);
  const double t = plant_math::tanh(v / f.stiction_v_rad_s);
  const double level = f.fc_nm + f.fs_nm * e;
  *slope = f.scale * (f.bf_nms_per_rad + level * (1.0 - t * t) / f.stiction_v_rad_s -
                      2.0 * f.ftau_s2_per_rad2 * v * f.fs_nm * e * t);
  return f.scale * (f.bf_nms_per_rad * v + level * t +
                    f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q));
}

// Held over one control period (the ramp moves by < 1e-4 of itself per period
// at 1 kHz over 120 s). A change drops ROS2's terms kept from the last
// period's end: they hold the old friction.
void Plant::drift_friction(double t) {
  const double s = p_.friction_drift.scale_at(t);
  if (s == p_.joints[0].friction.scale) return;
  for (int i = 0; i < n_; ++i) p_.joints[i].friction.scale = s;
  start_terms_valid_ = false;
}

}  // namespace mrm::sim
