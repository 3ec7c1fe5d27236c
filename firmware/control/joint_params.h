// SPDX-License-Identifier: Apache-2.0
// Every parameter of one joint's controller, declared once (see param_table.h).
// Values are MOTOR SIDE (torques in Nm at the rotor, before the gear) unless the
// name says link; angles are link angles in rad. Defaults are the law's
// starting values (docs/control-law.md) for condition one; config/conditions.yaml
// and the bench files set them for real runs, and every key must be there.
#pragma once

#include <cstddef>

#include "firmware/control/param_table.h"

namespace mrm::control {
// clang-format off
#define MRM_VELOCITY_SOURCES(C)                       \
  C(kFilteredDifference, "filtered_difference")       \
  C(kEsoX2,              "eso_x2")
// clang-format on
MRM_PARAM_ENUM(VelocitySource, MRM_VELOCITY_SOURCES)
// Which position sensors a module has: the encoder on the link (after the
// torque sensor), the motor encoder (before the gear), or both.
// clang-format off
#define MRM_POSITION_SENSORS(C) \
  C(kLink,  "link")             \
  C(kMotor, "motor")            \
  C(kBoth,  "both")
// clang-format on
MRM_PARAM_ENUM(PositionSensors, MRM_POSITION_SENSORS)
// clang-format off
#define MRM_STRIBECK_VELOCITIES(C)                    \
  C(kDesired,  "desired")                             \
  C(kMeasured, "measured")
// clang-format on
MRM_PARAM_ENUM(StribeckVelocity, MRM_STRIBECK_VELOCITIES)
}  // namespace mrm::control

// The module's declaration of its torque sensor and position sensors
// (docs/control-law.md, the elastic joint). Optional in a config file: absent
// is the rigid sensor of the paper's Assumption 1 with a link encoder, and
// the law is then exactly the rigid one.
// clang-format off
#define MRM_JOINT_MODULE_DECLARATION(X, E)                                                        \
  X(torque_sensor_stiffness_nm_per_rad, 0.0, 0.0, 1e7, "Nm/rad", "torque sensor stiffness Ks, link side; 0 = rigid (Assumption 1)") \
  X(torque_sensor_damping_ratio,        0.0, 0.0, 10.0, "1",     "torque sensor damping ratio, Ds = 2 zeta sqrt(Ks Im gamma^2) (with Ks > 0)") \
  E(position_sensors, PositionSensors, kLink, "position sensors of the module: link encoder, motor encoder (before the gear), or both")
// clang-format on

// clang-format off
#define MRM_JOINT_CONTROL_PARAMS(X, E)                                                            \
  X(period_s,               1e-3,   1e-5,  1e-1, "s",          "control period h")               \
  X(rotor_inertia_kgm2,     1.2e-5, 1e-9,  1.0,  "kg*m^2",     "rotor inertia Im (Table 1: 120 g*cm^2)") \
  X(gear_ratio,             100.0,  1.0,   1e4,  "1",          "reduction ratio gamma (paper's 0.9 is a typo; note)") \
  X(bf_hat_nms_per_rad,     12e-3,  0.0,   10.0, "Nm*s/rad",   "viscous friction estimate b_f (Table 1)") \
  X(fc_hat_nm,              30e-3,  0.0,   10.0, "Nm",         "Coulomb friction estimate f_c (Table 1)") \
  X(fs_hat_nm,              40e-3,  0.0,   10.0, "Nm",         "static friction estimate f_s (Table 1)") \
  X(ftau_hat_s2_per_rad2,   20.0,   0.0,   1e4,  "s^2/rad^2",  "Stribeck coefficient estimate f_tau (Table 1)") \
  X(eta_per_s,              5.0,    1e-3,  1e3,  "1/s",        "filtered-error gain eta (paper's lambda/eta/k1)") \
  X(beta,                   1.2,    0.0,   1e3,  "1/s",        "TSM gain beta (Table 1)") \
  X(tsm_p,                  5.0,    1.0,   99.0, "1",          "TSM exponent denominator p (Table 1)") \
  X(tsm_q,                  3.0,    1.0,   99.0, "1",          "TSM exponent numerator q, q/p in (0.5, 1)") \
  X(k_per_s,                1.2,    0.0,   1e3,  "1/s",        "sliding-surface gain k (Table 1)") \
  X(tsm_delta_rad,          1e-3,   1e-9,  1.0,  "rad",        "TSM C1 blending threshold delta") \
  X(torque_fb_direct_share, 0.7,    0.0,   1.0,  "1",          "share alpha of tau_s/gamma fed back directly (docs/loop-analysis.md)") \
  X(torque_fb_lowpass_hz,   1.5,    1e-3,  1e3,  "Hz",         "low-pass carrying the other 1 - alpha of the torque feedback") \
  X(torque_fb_start_s,      0.3,    0.0,   10.0, "s",          "after start, tau_s/gamma is fed back whole for this long (takes up gravity)") \
  X(eso_omega0_rad_s,       400.0,  1.0,   1e4,  "rad/s",      "ESO bandwidth omega0 (gains 3w0, 3w0^2, w0^3)") \
  X(eso_ramp_s,             0.2,    0.0,   10.0, "s",          "ESO bandwidth ramp-up time after start") \
  E(velocity_source,        VelocitySource, kFilteredDifference, "velocity the law uses: the filtered backward difference of q, or the ESO's x2") \
  X(velocity_filter_hz,     150.0,  1.0,   1e4,  "Hz",         "low-pass cut-off of the backward difference") \
  X(friction_v_eps_rad_s,   5e-3,   1e-6,  1.0,  "rad/s",      "boundary of sat(w/v_eps) replacing sgn in friction") \
  X(rho_f_nm,               3e-3,   0.0,   1.0,  "Nm",         "robust gain rho_f against f_q (unmodelled friction)") \
  X(eps_f_rad_s,            0.02,   1e-6,  10.0, "rad/s",      "boundary layer of the rho_f term, on s") \
  X(rho_n_nm,               2.5e-3, 0.0,   1.0,  "Nm",         "per-parameter robust gain rho_n (each of 4)") \
  X(eps_n,                  0.02,   1e-6,  10.0, "Y_n*rad/s",  "boundary layer of the per-parameter term") \
  X(adapt_gain,             1e-4,   0.0,   1.0,  "1",          "adaptation gain K (K = adapt_gain * I)") \
  X(adapt_deadzone_rad_s,   2e-4,   0.0,   1.0,  "rad/s",      "no adaptation while |s| is below this") \
  X(adapt_bound_frac,       0.5,    0.0,   1.0,  "1",          "projection: |theta_n| <= frac * nominal_n") \
  X(friction_scale_gain_per_s, 0.0, 0.0,  100.0, "1/s",        "ADRC: rate of the friction-scale observer (0: off, scale 1)") \
  X(friction_scale_min,     0.4,    0.0,   1.0,  "1",          "ADRC: the friction scale's projection, lower end") \
  X(friction_scale_max,     1.8,    1.0,   10.0, "1",          "ADRC: the friction scale's projection, upper end") \
  X(friction_scale_floor_nm, 0.01,  1e-6,  1.0,  "Nm",         "ADRC: the observer's step is normalised by f_model^2 + this^2") \
  X(friction_scale_band,    0.12,   0.0,   0.5,  "1",          "ADRC: the law applies scale 1 while the estimate is within this of 1, the estimate beyond twice this") \
  X(friction_scale_dip_exponent, 1.0, 0.0, 3.0, "1",          "ADRC: with the Stribeck term at v, its slope is compensated for lambda^this - 1") \
  E(stribeck_velocity,      StribeckVelocity, kDesired, "ADRC: the Stribeck term of the feed-forward at the desired or the measured velocity (its sign always at the desired)") \
  X(tau_max_nm,             0.5,    1e-4,  100., "Nm",         "motor torque limit") \
  X(baseline_rho_h_nm,      10e-3,  0.0,   1.0,  "Nm",         "baseline switching gain rho_h") \
  X(baseline_eps_h_rad_s,   0.01,   1e-6,  10.0, "rad/s",      "baseline sat boundary (sat variant only)") \
  MRM_JOINT_MODULE_DECLARATION(X, E)
// clang-format on

namespace mrm::control {

struct JointControlParams {
  MRM_PARAM_MEMBERS(MRM_JOINT_CONTROL_PARAMS)
};

// The declaration table: name, unit, range, member, doc of every parameter.
const ParamInfo<JointControlParams>* joint_control_param_table(size_t* count) noexcept;

// True for a key of MRM_JOINT_MODULE_DECLARATION: a config file may leave it out.
bool joint_control_param_optional(const char* name) noexcept;

// The module declares an elastic torque sensor (the law's elastic path).
inline bool is_elastic(const JointControlParams& p) noexcept {
  return p.torque_sensor_stiffness_nm_per_rad > 0.0;
}

}  // namespace mrm::control
