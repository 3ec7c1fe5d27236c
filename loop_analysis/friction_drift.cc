// SPDX-License-Identifier: Apache-2.0
#include "loop_analysis/friction_drift.h"

#include <algorithm>
#include <cmath>

#include "firmware/control/friction_scale_observer.h"
#include "firmware/control/math.h"

namespace mrm::analysis {

std::vector<LoopPoint> drift_grid(const control::JointControlParams& p, const DriftRange& r) {
  const double v_eps = p.friction_v_eps_rad_s;
  const double velocities[] = {0.0,  0.5 * v_eps, 2.0 * v_eps, 0.05, 0.08, 0.1, 0.12,
                               0.13, 0.16,        0.2,         0.3,  0.5,  1.0};
  const bool observer = p.friction_scale_gain_per_s > 0.0;
  std::vector<LoopPoint> grid;
  for (int k = 0; k <= 11; ++k) {
    const double sigma = r.lo + (r.hi - r.lo) * k / 11.0;
    for (const bool ftau_too : {true, false}) {
      const double b = sigma * p.bf_hat_nms_per_rad, fc = sigma * p.fc_hat_nm,
                   fs = sigma * p.fs_hat_nm,
                   ftau = (ftau_too ? sigma : 1.0) * p.ftau_hat_s2_per_rad2;
      for (const double err : {-r.lag, 0.0, r.lag}) {
        const double est = std::clamp(sigma + err, p.friction_scale_min, p.friction_scale_max);
        const double lam =
            observer ? control::FrictionScaleObserver::applied_of(est, p.friction_scale_band) : 1.0;
        for (const double w : velocities) {
          const double e = std::exp(-ftau * w * w);
          const double dsigma = (std::fabs(w) < v_eps) ? 1.0 / v_eps : 0.0;
          const double c =
              b + (fc + fs * e) * dsigma - 2.0 * fs * ftau * w * e * control::sat(w / v_eps);
          for (double ratio = 0.0; ratio <= r.max_inertia_ratio * 1.0000001;
               ratio = (ratio < 0.05) ? 0.05 : ratio * 1.25) {
            LoopPoint at;
            at.carried_inertia_ratio = ratio;
            at.friction_slope_nms = c;
            at.velocity_rad_s = w;
            at.friction_scale = lam;
            grid.push_back(at);
          }
        }
      }
    }
  }
  return grid;
}

WorstCase drift_worst_case(const control::JointControlParams& p, const DriftRange& r) {
  return worst_case_over(p, drift_grid(p, r), LawVariant::kFirmware);
}

}  // namespace mrm::analysis
