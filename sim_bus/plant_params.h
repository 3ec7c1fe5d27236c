// SPDX-License-Identifier: Apache-2.0
// Parameters of the simulated manipulator (docs/control-law.md, "A plant to
// simulate"): an n-joint serial chain of revolute joints, each joint a module
// with a rotor behind a reduction and a joint torque sensor. Joint 1 turns
// about a horizontal axis; each later joint's axis is either parallel to the
// previous one (all parallel: the planar chain in a vertical plane) or turned
// 90 degrees about the previous link (alternating axes, see JointAxis).
// These are the TRUE values; the controller only knows its estimates.
//
// Every number a bench file sets is declared once here, in an X-macro list
// with its default, range, unit and meaning (firmware/control/param_table.h):
// the struct, the loader's checks (arm_config/arm_loader) and
// `mrm-lab params` expand the same list.
#pragma once

#include <cstddef>

#include "firmware/control/param_table.h"

// clang-format off
// X(name, default, min, max, unit, doc)
#define MRM_TRUE_FRICTION_PARAMS(X, E)                                                            \
  X(bf_nms_per_rad,   13e-3, 0.0,  10.0, "Nm*s/rad",  "true viscous friction (motor side)")       \
  X(fc_nm,            34e-3, 0.0,  10.0, "Nm",        "true Coulomb friction")                    \
  X(fs_nm,            36e-3, 0.0,  10.0, "Nm",        "true static friction")                     \
  X(ftau_s2_per_rad2, 22.0,  0.0,  1e4,  "s^2/rad^2", "true Stribeck coefficient")                \
  X(fq_amplitude_nm,  3e-3,  0.0,  10.0, "Nm",        "position-dependent ripple fq = A sin(k q)") \
  X(fq_wavenumber,    3.0,   0.0,  1e3,  "1/rad",     "ripple wavenumber k")                      \
  X(stiction_v_rad_s, 5e-3,  1e-7, 1.0,  "rad/s",     "sgn(v) smoothed as tanh(v / this)")

#define MRM_JOINT_PLANT_PARAMS(X, E)                                                              \
  X(link_mass_kg,       1.0,    1e-6, 1e3,  "kg",     "link mass")                                \
  X(link_length_m,      0.25,   1e-4, 10.0, "m",      "joint axis to the next joint's axis")      \
  X(link_com_m,         0.12,   0.0,  10.0, "m",      "centre of mass from the joint axis, along the link (at most link_length_m)") \
  X(link_inertia_kgm2,  0.01,   1e-9, 1e3,  "kg*m^2", "about the centre of mass, parallel to the joint axis") \
  X(disturbance_gain,   1.0,    0.0,  10.0, "1",      "share of the human-contact torque this joint sees")

#define MRM_PLANT_PARAMS(X, E)                                                                    \
  X(gravity_m_s2,                9.81, 0.0, 100.0, "m/s^2",  "gravity, along -y of the base")     \
  E(sensor_model,     SensorModel,     kRigid, "the joint torque sensor: rigid (the paper's Assumption 1) or a stiff spring") \
  X(spring_stiffness_nm_per_rad, 1e4,  1.0, 1e8,   "Nm/rad", "torque sensor stiffness (sensor_model spring)") \
  X(spring_damping_ratio,        0.07, 0.0, 10.0,  "1",      "torque sensor damping ratio (sensor_model spring)") \
  E(disturbance_mode, DisturbanceMode, kA,     "where contact acts: A link side, sensed; B in the motor equation, unsensed")

// How the true friction drifts over a run (all optional; the defaults, 1 and
// 1, are the plant as it was, bit for bit): every joint's whole friction
// (viscous, Coulomb, Stribeck, ripple) times a scale that goes linearly from
// friction_scale_start at t = 0 to friction_scale_end at t = friction_ramp_s
// and stays there. Harmonic-drive friction moves by ~2x between a cold and a
// warm joint; the controller is never told (it keeps its estimates).
#define MRM_FRICTION_DRIFT_PARAMS(X, E)                                                           \
  X(friction_scale_start, 1.0,   0.05, 20.0, "1", "optional: true friction times this at t = 0")   \
  X(friction_scale_end,   1.0,   0.05, 20.0, "1", "optional: ... times this from t = friction_ramp_s on (linear in between)") \
  X(friction_ramp_s,      120.0, 1e-3, 1e6,  "s", "optional: how long the scale takes from start to end")

// The choices of the enum settings (the file's names), and the optional ones
// read by hand: axis (per joint) and integrator.
#define MRM_SENSOR_MODELS(C) C(kRigid, "rigid") C(kSpring, "spring")
#define MRM_DISTURBANCE_MODES(C) C(kA, "A") C(kB, "B")
#define MRM_JOINT_AXES(C) C(kParallel, "parallel") C(kPerpendicular, "perpendicular")
#define MRM_INTEGRATORS(C) C(kRk4, "rk4") C(kRosenbrock2, "rosenbrock2")

#define MRM_SENSOR_PARAMS(X, E)                                                                   \
  X(encoder_resolution_rad, 7.7e-6, 1e-9,  0.1,  "rad", "encoder quantization step")             \
  X(torque_bias_nm,         0.015,  -10.0, 10.0, "Nm",  "joint torque sensor bias")              \
  X(torque_noise_sigma_nm,  0.01,   0.0,   10.0, "Nm",  "joint torque sensor noise, standard deviation")
// clang-format on

namespace mrm::sim {

constexpr int kMaxJoints = 16;  // arm::kMaxJoints (checked in bench_config.h)

struct TrueFriction {  // motor side, evaluated at the link-equivalent rotor velocity
  MRM_PARAM_MEMBERS(MRM_TRUE_FRICTION_PARAMS)
  double scale = 1.0;  // the drift's factor now (FrictionDrift): not a file key
};

struct FrictionDrift {
  MRM_PARAM_MEMBERS(MRM_FRICTION_DRIFT_PARAMS)
  // The scale at time t [s] of the run.
  double scale_at(double t) const noexcept {
    if (t >= friction_ramp_s) return friction_scale_end;
    return friction_scale_start +
           (friction_scale_end - friction_scale_start) * (t / friction_ramp_s);
  }
};

// Joint i's axis relative to joint i-1's, in link i-1's frame (x along the
// link, z its joint axis, y = z x x: the direction the link's tip moves when
// its joint turns positive). kParallel: z_i = z_{i-1}. kPerpendicular: link
// i-1's frame turned -90 degrees about x, so z_i = y_{i-1} (and x_i = x_{i-1}
// at q_i = 0: the arm is straight along x at q = 0 in either case). Joint 1's
// axis is the base's z, horizontal (gravity -y); its own `axis` is not used.
MRM_PARAM_ENUM(JointAxis, MRM_JOINT_AXES)

struct JointPlantParams {
  JointAxis axis = JointAxis::kParallel;
  // link_inertia_kgm2 is about the axis through the centre of mass parallel
  // to the joint axis. A slender rod: the same about the other transverse
  // axis (the link's y), 0 about the link's own x (matters only when the axes
  // are not all parallel).
  MRM_PARAM_MEMBERS(MRM_JOINT_PLANT_PARAMS)
  // The module's own, declared and read with the arm (arm_config): the
  // controller knows them exactly.
  double rotor_inertia_kgm2 = 1.2e-5;
  double gear_ratio = 100.0;
  TrueFriction friction;
};

MRM_PARAM_ENUM(SensorModel, MRM_SENSOR_MODELS)
MRM_PARAM_ENUM(DisturbanceMode,
               MRM_DISTURBANCE_MODES)  // A: link side, sensed; B: motor eq., unsensed
// How the plant steps (plant.h): kRk4, classic Runge-Kutta; kRosenbrock2, the
// two-stage Rosenbrock-W method ROS2, linearly implicit in the friction's stiff
// velocity slope (and with the spring sensor in the spring), so that far fewer
// steps stay stable in the stiction zone and across the spring's mode.
MRM_PARAM_ENUM(Integrator, MRM_INTEGRATORS)

struct SensorParams {
  MRM_PARAM_MEMBERS(MRM_SENSOR_PARAMS)
};

struct PlantParams {
  int n = 2;
  JointPlantParams joints[kMaxJoints];
  MRM_PARAM_MEMBERS(MRM_PLANT_PARAMS)
  using Integrator = sim::Integrator;
  Integrator integrator = Integrator::kRk4;
  int substeps_per_cycle = 10;  // integrator steps per control period
  FrictionDrift friction_drift;
  SensorParams sensors;
};

// The declaration tables (name, unit, range, member, doc) of the lists above.
const control::ParamInfo<TrueFriction>* true_friction_param_table(size_t* count) noexcept;
const control::ParamInfo<JointPlantParams>* joint_plant_param_table(size_t* count) noexcept;
const control::ParamInfo<PlantParams>* plant_param_table(size_t* count) noexcept;
const control::ParamInfo<FrictionDrift>* friction_drift_param_table(size_t* count) noexcept;
const control::ParamInfo<SensorParams>* sensor_param_table(size_t* count) noexcept;

}  // namespace mrm::sim
