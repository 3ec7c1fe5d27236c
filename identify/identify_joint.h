// SPDX-License-Identifier: Apache-2.0
// One module identified from a trace alone (trace_series.h) and the module's
// declared, non-secret numbers (gear, period): its friction (friction_fit.h),
// the torque sensor's bias, and the inertia the motor sees in each posture
// of the multi-sine (rotor plus reflected link, from the applied torque
// alone: tau = J gamma qdd + f + gravity, gravity linearised around the
// posture), with the rotor's own inertia from the sensed torque besides,
// and the sensors' noise (what the tuning's noise bound needs).
// A trace that cannot give these is refused, naming what is missing.
#pragma once

#include <string>
#include <vector>

#include "identify/friction_fit.h"
#include "identify/sensor_noise.h"
#include "identify/trace_series.h"

namespace mrm::identify {

struct ModuleDeclared {
  double gear_ratio = 100.0;
  double period_s = 1e-3;
};

struct PostureInertia {
  std::vector<double> angles;  // every joint's mean angle over the run [rad]
  Estimate motor_inertia;      // kg*m^2, motor side: Im + M_ii / gamma^2
  Estimate rotor_inertia;      // kg*m^2: Im alone (sensed-torque equation)
  double t0 = 0.0, t1 = 0.0;   // trace time of the run [s]
  double residual_rms = 0.0;   // Nm
};

struct JointIdentification {
  bool ok = false;
  std::string error;  // what is missing, when !ok
  FrictionFit friction;
  Estimate bias_nm;  // link side
  std::vector<PostureInertia> inertia;
  std::vector<SteadyBlock> blocks;                  // the Stribeck data, for the report
  double fastest_sweep = 0.0, slowest_sweep = 0.0;  // |v| of the steady blocks [rad/s]
  MeasuredNoise noise;  // the encoder's and the torque sensor's (sensor_noise.h)
};

// joint: 0-based.
JointIdentification identify_joint(const TraceSeries& trace, int joint, const ModuleDeclared& m);

}  // namespace mrm::identify
