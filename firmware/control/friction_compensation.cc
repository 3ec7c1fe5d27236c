// SPDX-License-Identifier: Apache-2.0
#include "firmware/control/friction_compensation.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::control {

FrictionFeedforward friction_feedforward(const FrictionEstimate& est, double v, double w,
                                         double v_eps) noexcept {
  const double sigma = sat(w / v_eps);
  const double stribeck = elementary::exp(-est.ftau * w * w);
  FrictionFeedforward out;
  out.f_hat = est.bf * v + (est.fc + est.fs * stribeck) * sigma;
  out.Y << v, sigma, stribeck * sigma, -est.fs * w * w * stribeck * sigma;
  return out;
}

double friction_model_measured(const FrictionEstimate& est, double v, double w,
                               double v_eps) noexcept {
  return est.bf * v + (est.fc + est.fs * elementary::exp(-est.ftau * v * v)) * sat(w / v_eps);
}

double saturated_robust_term(double s, double rho_f, double eps_f) noexcept {
  return -rho_f * sat(s / eps_f);
}

Vec4 per_parameter_robust_term(const Row4& Y, double s, double rho_n, double eps_n) noexcept {
  Vec4 u;
  for (int n = 0; n < 4; ++n) u[n] = -rho_n * sat(Y[n] * s / eps_n);
  return u;
}

RobustFriction robust_friction(const FrictionEstimate& est, const RobustFrictionGains& g, double v,
                               double w, double s) noexcept {
  RobustFriction out;
  out.ff = friction_feedforward(est, v, w, g.v_eps);
  out.u_u = saturated_robust_term(s, g.rho_f, g.eps_f);
  out.u_pv = per_parameter_robust_term(out.ff.Y, s, g.rho_n, g.eps_n);
  return out;
}

void AdaptiveFrictionIntegral::configure(const Vec4& nominal, double bound_frac, double gain,
                                         double deadzone) noexcept {
  bound_ = nominal.cwiseAbs() * bound_frac;
  gain_ = gain;
  deadzone_ = deadzone;
  theta_.setZero();
}

bool AdaptiveFrictionIntegral::update(const Row4& Y, double s, double h,
                                      int saturation_dir) noexcept {
  if (std::fabs(s) < deadzone_) return false;
  const Vec4 step = -h * gain_ * Y.transpose() * s;
  // The command contains Y theta: skip a step that would deepen saturation.
  const double d_command = dot4(Y, step);
  if ((saturation_dir > 0 && d_command > 0.0) || (saturation_dir < 0 && d_command < 0.0)) {
    return false;
  }
  const Vec4 before = theta_;
  theta_ = (theta_ + step).cwiseMax(-bound_).cwiseMin(bound_);
  return theta_ != before;
}

}  // namespace mrm::control
