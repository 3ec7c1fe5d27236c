// SPDX-License-Identifier: Apache-2.0
#include "loop_analysis/closed_loop_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>

#include "firmware/control/friction_compensation.h"
#include "firmware/control/math.h"
#include "firmware/control/terminal_sliding_mode.h"

namespace mrm::analysis {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

// Effective gain of the robust terms inside their boundary layers:
// u_u + Y u_pv = -K s with K = rho_f/eps_f + sum_n rho_n Y_n^2 / eps_n, the
// firmware's own regressor Y at the operating point (v = w).
double robust_gain(const control::JointControlParams& p, double w) {
  const control::FrictionEstimate est{p.bf_hat_nms_per_rad, p.fc_hat_nm, p.fs_hat_nm,
                                      p.ftau_hat_s2_per_rad2};
  const control::Row4 y = control::friction_feedforward(est, w, w, p.friction_v_eps_rad_s).Y;
  double k = p.rho_f_nm / p.eps_f_rad_s;
  for (int n = 0; n < 4; ++n) k += p.rho_n_nm * y[n] * y[n] / p.eps_n;
  return k;
}

// The feed-forward's slope in v: lambda b_f, and with the Stribeck term at v
// (step 4') its model slope for the part lambda^k - 1 (0 at lambda = 1).
double feedforward_slope(const control::JointControlParams& p, double w, double lambda) {
  double slope = lambda * p.bf_hat_nms_per_rad;
  if (p.stribeck_velocity == control::StribeckVelocity::kMeasured) {
    const double ftau = p.ftau_hat_s2_per_rad2;
    slope += (std::pow(lambda, p.friction_scale_dip_exponent) - 1.0) * -2.0 * p.fs_hat_nm * ftau *
             w * std::exp(-ftau * w * w) * control::sat(w / p.friction_v_eps_rad_s);
  }
  return slope;
}

double law_command(const control::JointControlParams& p, double w, double e, double edot,
                   double tau_fb, double x3, double lambda) {
  // The TSM's slope at e = 0 (its linear zone), from the firmware's own term.
  const double l1 = control::tsm_term(0.0, p.tsm_q / p.tsm_p, p.tsm_delta_rad).g_prime;
  const double s = edot + p.eta_per_s * e + p.beta * l1 * e;
  const double a_d = -p.eta_per_s * edot - p.beta * l1 * edot - p.k_per_s * s - e;
  const double f_hat = feedforward_slope(p, w, lambda) * edot;
  const double j = p.rotor_inertia_kgm2 * p.gear_ratio;
  return tau_fb + f_hat + j * (a_d - x3) - robust_gain(p, w) * s;
}

LoopVector loop_step(const control::JointControlParams& p, const LoopPoint& at, LawVariant law,
                     const LoopVector& x, double* tau_out) {
  const double h = p.period_s, gamma = p.gear_ratio;
  const double jm = p.rotor_inertia_kgm2 * gamma * gamma;  // rotor, link side
  const double m = at.carried_inertia_ratio * jm;
  const double kappa = m / (m + jm);
  const double c = at.friction_slope_nms;
  const bool whole = law == LawVariant::kWholeTorqueFeedback;
  LoopVector n = LoopVector::Zero();

  // The sample: encoder angle, and the rigid sensor's torque at the end of the
  // last interval under the torque held over it: tau_s = kappa gamma (tau - f).
  const double q = x[kQ];
  const double tau_sensed = kappa * (x[kTauPrev] - c * x[kQdot]);  // tau_s / gamma

  // Controller (adrc_controller.cc, same order).
  const double j = p.rotor_inertia_kgm2 * gamma, b0 = 1.0 / j;
  double x1 = x[kX1], x2 = x[kX2];
  const double x3 = x[kX3];
  if (!whole) x2 += -h * b0 * (tau_sensed - x[kTauSensedPrev]);  // sensor-synchronous ESO
  const double alpha_f = control::first_order_lowpass_gain(p.velocity_filter_hz, h);
  const double v_f = x[kVelFilt] + alpha_f * ((q - x[kQPrev]) / h - x[kVelFilt]);
  const double v = (p.velocity_source == mrm::control::VelocitySource::kEsoX2) ? x2 : v_f;
  const double lp_a = control::first_order_lowpass_gain(p.torque_fb_lowpass_hz, h);
  const double lp = x[kTorqueLp] + lp_a * (tau_sensed - x[kTorqueLp]);
  const double alpha = whole ? 1.0 : p.torque_fb_direct_share;
  const double tau_fb = alpha * tau_sensed + (1.0 - alpha) * lp;
  const double f_hat = feedforward_slope(p, at.velocity_rad_s, at.friction_scale) * v;
  const double tau = law_command(p, at.velocity_rad_s, q, v, tau_fb, x3, at.friction_scale);
  // ESO after the command (no ramp: the loop is past its start).
  const double w0 = p.eso_omega0_rad_s;
  const double eso[3] = {x1, x2, x3};
  eso_next(eso, q - x1, b0 * (tau - tau_sensed - f_hat), w0, h, &n[kX1]);
  n[kQPrev] = q;
  n[kVelFilt] = v_f;
  n[kTorqueLp] = lp;
  n[kTauSensedPrev] = tau_sensed;
  n[kTauPrev] = tau;

  // Plant over the interval, exact ZOH: (M + Jm) q'' = gamma (tau - c q').
  const double a = -gamma * c / (m + jm), bq = gamma / (m + jm);
  const double ea = std::exp(a * h);
  const double phi1 = std::fabs(a * h) > 1e-9 ? std::expm1(a * h) / a : h;
  const double phi2 = std::fabs(a * h) > 1e-9 ? (std::expm1(a * h) - a * h) / (a * a) : 0.5 * h * h;
  n[kQ] = q + phi1 * x[kQdot] + bq * phi2 * tau;
  n[kQdot] = ea * x[kQdot] + bq * phi1 * tau;
  if (tau_out) *tau_out = tau;
  return n;
}

LoopMatrix loop_matrix(const control::JointControlParams& p, const LoopPoint& at, LawVariant law) {
  LoopMatrix a;
  for (int i = 0; i < kLoopStates; ++i) {
    a.col(i) = loop_step(p, at, law, LoopVector::Unit(i));  // linear: the columns are A e_i
  }
  return a;
}

Spectrum spectrum(const control::JointControlParams& p, const LoopPoint& at, LawVariant law) {
  return spectrum_of(loop_matrix(p, at, law), p.period_s);
}

Spectrum spectrum_of(const Eigen::MatrixXd& a, double h) {
  Spectrum out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  for (int i = 0; i < a.rows(); ++i) {
    const std::complex<double> z = es.eigenvalues()[i];
    out.eigenvalues.push_back(z);
    out.spectral_radius = std::max(out.spectral_radius, std::abs(z));
    if (std::abs(z.imag()) < 1e-12 || std::abs(z) < 0.3) continue;
    const std::complex<double> sc = std::log(z) / h;
    const double wn = std::abs(sc);
    const double zeta = -sc.real() / wn;
    if (zeta < out.min_damping) {
      out.min_damping = zeta;
      out.min_damping_hz = std::abs(sc.imag()) / (2.0 * kPi);
    }
  }
  return out;
}

std::vector<LoopPoint> family_grid(const control::JointControlParams& p, const FamilyRange& r) {
  // The friction slope is that of the module's own model at the desired
  // velocity w, d/dv [b v + (fc + fs e^(-ftau v^2)) sat(v / v_eps)], with each
  // of b, fc, fs, ftau off by +-friction_error (all 16 corners): the
  // Stribeck dip (negative, near w = 1/sqrt(2 ftau)) and the stiction zone
  // (steep, |w| < v_eps) included. An arm's true friction is unknown to the
  // module; this is the range its estimates vouch for.
  const double v_eps = p.friction_v_eps_rad_s;
  const double velocities[] = {0.0,  0.5 * v_eps, 2.0 * v_eps, 0.05, 0.1, 0.13,
                               0.16, 0.2,         0.3,         0.5,  1.0};
  std::vector<double> slope_at[std::size(velocities)];
  for (int corner = 0; corner < 16; ++corner) {
    const auto k = [&](int bit) {
      return (corner >> bit & 1) ? 1.0 + r.friction_error : 1.0 - r.friction_error;
    };
    const double b = k(0) * p.bf_hat_nms_per_rad, fc = k(1) * p.fc_hat_nm, fs = k(2) * p.fs_hat_nm,
                 ftau = k(3) * p.ftau_hat_s2_per_rad2;
    for (size_t i = 0; i < std::size(velocities); ++i) {
      const double w = velocities[i];
      const double e = std::exp(-ftau * w * w);
      const double sigma = control::sat(w / v_eps);
      const double dsigma = (std::fabs(w) < v_eps) ? 1.0 / v_eps : 0.0;
      slope_at[i].push_back(b + (fc + fs * e) * dsigma - 2.0 * fs * ftau * w * e * sigma);
    }
  }
  // Carried inertias 0, 0.05, then steps of x1.25, and the range's end
  // itself: the steps alone stop at 50.5 of 60 (tests/loop_analysis).
  std::vector<double> ratios;
  for (double ratio = 0.0; ratio < r.max_inertia_ratio * (1.0 - 1e-9);
       ratio = (ratio < 0.05) ? 0.05 : ratio * 1.25) {
    ratios.push_back(ratio);
  }
  ratios.push_back(r.max_inertia_ratio);
  std::vector<LoopPoint> grid;
  for (double ratio : ratios) {
    for (size_t i = 0; i < std::size(velocities); ++i) {
      const auto [lo, hi] = std::minmax_element(slope_at[i].begin(), slope_at[i].end());
      for (double c : {*lo, 0.5 * (*lo + *hi), *hi}) grid.push_back({ratio, c, velocities[i]});
    }
  }
  return grid;
}

WorstCase worst_case(const control::JointControlParams& p, const FamilyRange& r, LawVariant law) {
  return worst_case_over(p, family_grid(p, r), law);
}

WorstCase worst_case_over(const control::JointControlParams& p, const std::vector<LoopPoint>& grid,
                          LawVariant law) {
  return worst_over(grid, [&](const LoopPoint& at) { return spectrum(p, at, law); });
}

}  // namespace mrm::analysis
