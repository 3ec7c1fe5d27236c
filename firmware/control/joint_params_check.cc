// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/joint_params_check.h"

namespace mrm::control {

ParamCheck check_joint_control(const JointControlParams& p) noexcept {
  ParamCheck c;
  size_t n = 0;
  const ParamInfo<JointControlParams>* table = joint_control_param_table(&n);
  for (size_t i = 0; i < n; ++i) {
    const double v = table[i].get(p);
    if (!(v >= table[i].min && v <= table[i].max)) {  // NaN fails too
      c.rule = ParamRule::kRange;
      c.what = table[i].name;
      c.value = v;
      c.requirement = "must lie in the declared range";
      c.min = table[i].min;
      c.max = table[i].max;
      return c;
    }
  }
  const double r = p.tsm_q / p.tsm_p;
  if (!(r > 0.5 && r < 1.0)) {
    c.rule = ParamRule::kTsmExponent;
    c.what = "tsm_q / tsm_p";
    c.value = r;
    c.requirement = "must lie in (0.5, 1) for a nonsingular terminal sliding mode";
    return c;
  }
  const double w0h = p.eso_omega0_rad_s * p.period_s;
  if (w0h >= 1.0) {  // forward Euler: the observer's own poles sit at 1 - w0 h
    c.rule = ParamRule::kEsoBandwidth;
    c.what = "eso_omega0_rad_s * period_s";
    c.value = w0h;
    c.requirement = "must be below 1 (the forward-Euler observer's poles are at 1 - omega0 h)";
    return c;
  }
  // Discrete boundary layers (docs/control-law.md step 5): b0 h (rho_f/eps_f +
  // sum rho_n Y_n^2 / eps_n) <= 0.5, with |Y_n| <= 1 for the sat entries and
  // the velocity entry bounded by 1 rad/s.
  const double b0h = p.period_s / (p.rotor_inertia_kgm2 * p.gear_ratio);
  const double layer = b0h * (p.rho_f_nm / p.eps_f_rad_s + 3.0 * p.rho_n_nm / p.eps_n);
  if (layer > 0.5) {
    c.rule = ParamRule::kBoundaryLayer;
    c.what = "b0 h (rho_f/eps_f + 3 rho_n/eps_n)";
    c.value = layer;
    c.requirement = "must not exceed 0.5 (boundary layers too thin for the sample rate)";
    return c;
  }
  return c;
}

}  // namespace mrm::control
