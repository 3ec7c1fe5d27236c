// SPDX-License-Identifier: Apache-2.0
#include "interaction_eval/momentum_observer.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::eval {

MomentumObserver::MomentumObserver(const control::JointControlParams& m,
                                   const MomentumObserverParams& p)
    : friction_{m.bf_hat_nms_per_rad, m.fc_hat_nm, m.fs_hat_nm, m.ftau_hat_s2_per_rad2},
      h_(m.period_s),
      j_(m.rotor_inertia_kgm2 * m.gear_ratio),
      gamma_(m.gear_ratio),
      tau_max_(m.tau_max_nm),
      v_eps_(m.friction_v_eps_rad_s),
      k_(p.gain_per_s) {}

double MomentumObserver::step(double q, double tau_s, double tau_cmd) noexcept {
  if (!started_) {
    started_ = true;
    q_prev_ = q;
    u_prev_ = 0.0;
    return r_;
  }
  // The backward difference is the mean velocity over the last period: the
  // momentum at its middle; the input over that period is the last cycle's.
  const double v = (q - q_prev_) / h_;
  q_prev_ = q;
  const double p = j_ * v;
  if (!have_v_) {
    have_v_ = true;
    p0_ = p;
  } else {
    integral_ += h_ * (u_prev_ + r_);
    r_ = k_ * (p - p0_ - integral_);
  }
  const double f = control::friction_model_measured(friction_, v, v, v_eps_);
  u_prev_ = control::clip(tau_cmd, tau_max_) - f - tau_s / gamma_;
  return r_;
}

}  // namespace mrm::eval
