// SPDX-License-Identifier: Apache-2.0
// What the sensors' noise costs a gain set, from the linear loop of
// closed_loop_model.h: the encoder's white noise (its quantisation, step^2/12,
// plus any random noise) enters where the law reads the angle (the velocity
// filter, the TSM error, the ESO innovation), the torque sensor's enters the
// sensed torque. The stationary covariance of the loop driven by them (a
// discrete Lyapunov equation) gives the RMS of the applied torque, of its
// change per period (the torque's total variation per second is
// sqrt(2/pi) rms(dtau) / h for a Gaussian ripple), of the link velocity and
// of the velocity the law reads.
// A wider ESO or velocity filter passes more of the noise: this is what the
// stability margins do not see (identify/tuning.h bounds it).
//
// Analysis only (it allocates).
#pragma once

#include "loop_analysis/closed_loop_model.h"

namespace mrm::analysis {

struct SensorNoise {
  double encoder_rms_rad = 0.0;  // per sample, white (quantisation: step / sqrt(12))
  double torque_rms_nm = 0.0;    // per sample, white, link side (tau_s)
};

struct NoiseGain {
  double torque_rms_nm = 0.0;       // applied motor torque
  double dtorque_rms_nm = 0.0;      // its change per period
  double torque_tv_nm_s = 0.0;      // sqrt(2/pi) dtorque_rms / h: the total variation per second
  double velocity_rms_rad_s = 0.0;  // the link's true velocity
  double law_velocity_rms_rad_s = 0.0;  // the velocity the law reads (velocity_source)
  bool stable = true;                   // false: no stationary ripple (spectral radius >= 1)
};

// At one point of the loop; the torque sensor's noise needs a carried inertia
// (at 0 it carries nothing and is left out).
NoiseGain noise_gain(const control::JointControlParams& p, const LoopPoint& at, LawVariant law,
                     const SensorNoise& noise);

}  // namespace mrm::analysis
