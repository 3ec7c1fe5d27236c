// SPDX-License-Identifier: Apache-2.0
// The linearised closed loop of ONE elastic joint: the ADRC law's elastic
// path (firmware/control/elastic_sensing.h: the ESO on the rotor angle, the
// position error on the rotor angle less the low-passed deflection) around
// a rotor Jm = Im gamma^2 (link side) coupled to the carried link inertia M
// through the torque sensor's spring Ks and damper Ds, friction slope c at
// the rotor. Exact zero-order hold, the sensors (link encoder, motor
// encoder, torque) sampled at the interval's end. docs/loop-analysis.md,
// "The elastic joint"; tests/loop_analysis/elastic_model_test.cc checks it
// against the firmware. Not on the real-time path (it allocates).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "loop_analysis/closed_loop_model.h"

namespace mrm::analysis {

// The true sensor (the law is told the module's declaration, p's
// torque_sensor_* and position_sensors).
struct ElasticPoint {
  LoopPoint loop;                     // carried inertia, friction slope, velocity
  double stiffness_nm_per_rad = 1e4;  // true Ks
  double damping_ratio = 0.07;        // true zeta: Ds = 2 zeta sqrt(Ks Jm)
};

enum ElasticState : int {
  kEq = 0,    // link angle [rad]
  kEqdot,     // link velocity
  kEth,       // link-equivalent rotor angle
  kEthdot,    // its velocity
  kETauPrev,  // last applied motor torque [Nm]
  kEPPrev,    // velocity filter: last position
  kEVelFilt,  // velocity filter: output
  kEX1,       // ESO (on the rotor angle)
  kEX2,
  kEX3,
  kETorqueLp,       // low-pass share of the torque feedback [Nm]
  kETauSensedPrev,  // the sensed torque the ESO assumed last step [Nm]
  kEDeflLp,         // low-passed deflection [rad]
  kElasticStates
};

using ElasticVector = Eigen::Matrix<double, kElasticStates, 1>;
using ElasticMatrix = Eigen::Matrix<double, kElasticStates, kElasticStates>;

// One period: x(k+1) = A x(k); `tau_out` (optional) gets the applied torque.
ElasticVector elastic_step(const control::JointControlParams& p, const ElasticPoint& at,
                           const ElasticVector& x, double* tau_out = nullptr);
ElasticMatrix elastic_matrix(const control::JointControlParams& p, const ElasticPoint& at);
Spectrum elastic_spectrum(const control::JointControlParams& p, const ElasticPoint& at);

// The range an elastic module's law must hold on: the declared stiffness and
// damping (the module's own, p) each off by +-declaration_error, the carried
// inertia and friction of FamilyRange.
struct ElasticRange {
  FamilyRange family;
  double declaration_error = 0.2;
};
std::vector<ElasticPoint> elastic_grid(const control::JointControlParams& p, const ElasticRange& r);

using ElasticWorstCase = WorstOf<ElasticPoint>;
ElasticWorstCase elastic_worst_case(const control::JointControlParams& p, const ElasticRange& r);

}  // namespace mrm::analysis
