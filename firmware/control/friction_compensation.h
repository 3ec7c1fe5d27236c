// SPDX-License-Identifier: Apache-2.0
// Robust friction compensation with uncertainty decomposition (the paper's
// (3)-(6) and (13)-(19), with the errata of docs/control-law.md). Each term is a
// free function or a small fixed-size class so that tests can call it alone.
// HARD-REAL-TIME: nothing here allocates or throws.
#pragma once

#include <Eigen/Core>

namespace mrm::control {

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Row4 = Eigen::Matrix<double, 1, 4>;

struct FrictionEstimate {
  double bf;    // Nm*s/rad
  double fc;    // Nm
  double fs;    // Nm
  double ftau;  // s^2/rad^2
  Vec4 as_vector() const noexcept { return Vec4(bf, fc, fs, ftau); }
};

struct FrictionFeedforward {
  double f_hat;  // b v + (fc + fs e^(-ftau w^2)) sat(w/v_eps)       [Nm]
  Row4 Y;        // regressor [v, sigma, e sigma, -fs w^2 e sigma]
};

// Deviation (docs/control-law.md, step 4): the switching part uses the DESIRED velocity w
// through sat(w/v_eps) instead of sgn(measured velocity), which causes limit
// cycles at reversals; the viscous part uses the measured velocity v. The
// regressor is the corrected 1x4 row of (6): squared velocity, minus sign, and
// the estimate fs_hat in place of the unknown fs.
FrictionFeedforward friction_feedforward(const FrictionEstimate& est, double v, double w,
                                         double v_eps) noexcept;

// u_u = -rho_f sat(s / eps_f): bounds the unmodelled friction f_q (paper (13),
// on s instead of r: a deliberate deviation, the Lyapunov argument closes on s).
// The same model friction with its Stribeck term at the measured velocity v
// (the sign still sat(w / v_eps)): b v + (fc + fs e^(-ftau v^2)) sat(w/v_eps).
// Its slope in v is the model's own, Stribeck dip included, so that the
// feed-forward cancels the dip's negative damping (docs/loop-analysis.md,
// "Friction that drifts"); a sign on v would chatter at reversals, e^(-ftau v^2)
// is flat there.
double friction_model_measured(const FrictionEstimate& est, double v, double w,
                               double v_eps) noexcept;

double saturated_robust_term(double s, double rho_f, double eps_f) noexcept;

// u_pv, the 4-vector of per-parameter robust terms (paper (18)-(19)):
// u_pv_n = -rho_n sat(zeta_n / eps_n), zeta = Y^T s. The law adds Y u_pv.
Vec4 per_parameter_robust_term(const Row4& Y, double s, double rho_n, double eps_n) noexcept;

// The friction feed-forward and both robust terms on one sliding variable s:
// what the ADRC law (on s) and the baseline (on r) share, note steps 4-5.
struct RobustFrictionGains {
  double v_eps;         // rad/s
  double rho_f, eps_f;  // Nm, rad/s
  double rho_n, eps_n;  // Nm, Y_n*rad/s
};
struct RobustFriction {
  FrictionFeedforward ff;
  double u_u;  // -rho_f sat(s/eps_f)
  Vec4 u_pv;   // per-parameter terms; the law adds Y u_pv
};
RobustFriction robust_friction(const FrictionEstimate& est, const RobustFrictionGains& g, double v,
                               double w, double s) noexcept;

// The adaptive integral u_pc = theta_hat of the paper's (17), with projection
// and anti-windup: theta <- Proj[theta - h K Y^T s].
class AdaptiveFrictionIntegral {
 public:
  // bound_n = frac * |nominal_n|: each theta_n stays in [-bound_n, bound_n].
  void configure(const Vec4& nominal, double bound_frac, double gain, double deadzone) noexcept;
  void reset() noexcept { theta_.setZero(); }
  // saturation_dir: +1 when the applied torque is clipped at +tau_max, -1 at
  // -tau_max, 0 otherwise. An update that would push the command further into
  // saturation is skipped (anti-windup); so is one inside the dead zone of s.
  // Returns true when theta changed.
  bool update(const Row4& Y, double s, double h, int saturation_dir) noexcept;
  const Vec4& theta() const noexcept { return theta_; }
  const Vec4& bound() const noexcept { return bound_; }

 private:
  Vec4 theta_ = Vec4::Zero();
  Vec4 bound_ = Vec4::Zero();
  double gain_ = 0.0;
  double deadzone_ = 0.0;
};

}  // namespace mrm::control
