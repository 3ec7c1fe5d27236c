// SPDX-License-Identifier: Apache-2.0
// The friction of one module from its constant-velocity sweeps. The rotor's
// equation with the sensed link torque (the rigid torque sensor passes
// gamma (tau - f) - Im gamma^2 qdd to the link) gives, per sample,
//   y = tau - tau_s,measured / gamma
//     = bf v + (fc + fs exp(-f_tau v^2)) tanh(v / v_s) + A sin(k q) + B cos(k q) + c
// at a constant velocity v (motor torque, link velocity), where c = -bias / gamma
// carries the torque sensor's bias. Linear in bf, fc, fs, A, B, c; f_tau, v_s
// and the ripple's wavenumber k are found by 1-D searches (golden section on
// log scales, a grid then golden for k), each with linear least squares
// inside. Both sweep directions over the same angles separate the odd
// friction from the even ripple and bias. Confidence intervals: the
// least-squares covariance of all nine parameters, linearised at the optimum.
#pragma once

#include <string>
#include <vector>

namespace mrm::identify {

struct Estimate {
  double value = 0.0;
  double ci95 = 0.0;  // half width of the 95 % interval
};

// One averaged block of samples at a constant velocity.
struct SteadyBlock {
  double v = 0.0, q = 0.0, y = 0.0;
};

struct FrictionModel {
  double bf = 0.0, fc = 0.0, fs = 0.0, ftau = 0.0, vs = 1e-3;
  double ripple_sin = 0.0, ripple_cos = 0.0, ripple_k = 0.0, offset = 0.0;
  double at(double v, double q) const;  // the whole model
  double stribeck(double v) const;      // without ripple and offset
};

struct FrictionFit {
  bool ok = false;
  std::string error;
  FrictionModel model;
  Estimate bf, fc, fs, ftau, vs, offset, ripple_amplitude, ripple_k;
  double residual_rms = 0.0;
  std::vector<double> residuals;  // per block
};

FrictionFit fit_friction(const std::vector<SteadyBlock>& blocks);

}  // namespace mrm::identify
