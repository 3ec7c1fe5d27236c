// SPDX-License-Identifier: Apache-2.0
// The sensors' noise of one module, from its identification trace alone:
// what the tuning's noise bound needs (loop_analysis/noise_gain.h).
//  - The encoder's step: the least non-zero change of the angle between
//    samples (the slow sweeps move less than a step per period). Its white
//    equivalent is step / sqrt(12); a noisier encoder shows in the third
//    difference of the angle at constant velocity (var = 20 sigma^2 for white
//    noise, the motion's own third difference being negligible), taken
//    robustly (median absolute deviation) and used when larger.
//  - The torque sensor's: over windows of constant velocity the sensed
//    torque / gamma follows kappa x the applied torque plus a slow drift (the
//    rigid sensor); the residual of that least-squares fit, pooled, is the
//    sensor's own white noise (link side).
#pragma once

#include <vector>

#include "loop_analysis/noise_gain.h"

namespace mrm::identify {

struct MeasuredNoise {
  double encoder_step_rad = 0.0;
  analysis::SensorNoise noise;
};

// q: angle per cycle; y: sensed torque / gamma; tau_prev: the torque applied
// over the interval the sample closes; steady: constant velocity there.
MeasuredNoise measure_noise(const std::vector<double>& q, const std::vector<double>& y,
                            const std::vector<double>& tau_prev, const std::vector<char>& steady,
                            double gear_ratio);

}  // namespace mrm::identify
