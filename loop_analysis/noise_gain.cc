// SPDX-License-Identifier: Apache-2.0
#include "loop_analysis/noise_gain.h"

#include <Eigen/Dense>
#include <cmath>

namespace mrm::analysis {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The law's applied torque as a row: tau = c x for the loop's state x.
Eigen::RowVectorXd torque_row(const control::JointControlParams& p, const LoopPoint& at,
                              LawVariant law) {
  Eigen::RowVectorXd c(kLoopStates);
  for (int i = 0; i < kLoopStates; ++i) {
    double tau = 0.0;
    loop_step(p, at, law, LoopVector::Unit(i), &tau);
    c[i] = tau;
  }
  return c;
}

}  // namespace

NoiseGain noise_gain(const control::JointControlParams& p, const LoopPoint& at, LawVariant law,
                     const SensorNoise& noise) {
  NoiseGain out;
  const LoopMatrix a = loop_matrix(p, at, law);
  const Spectrum s = spectrum_of(a, p.period_s);
  if (s.spectral_radius >= 1.0) {
    out.stable = false;
    return out;
  }
  const Eigen::RowVectorXd c = torque_row(p, at, law);
  // Inputs. The angle is read once per period, and loop_step reads the
  // plant's angle x[kQ] as the sample: its column less the plant's own carry
  // of the angle (row kQ, 1) is what a measurement error alone does. The
  // sensed torque is kappa x[kTauPrev] and x[kTauPrev] enters nowhere else: its
  // column over kappa is what a sensed-torque error does.
  const int n = kLoopStates;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 2);
  Eigen::RowVectorXd d = Eigen::RowVectorXd::Zero(2);  // the same inputs to the torque
  b.col(0) = a.col(kQ) - LoopVector::Unit(kQ);
  d[0] = c[kQ];
  const double jm = p.rotor_inertia_kgm2 * p.gear_ratio * p.gear_ratio;
  const double m = at.carried_inertia_ratio * jm;
  const double kappa = m / (m + jm);
  if (kappa > 1e-9) {
    // tau_s / gamma is what the law reads: the link-side noise over gamma.
    b.col(1) = a.col(kTauPrev) / kappa;
    d[1] = c[kTauPrev] / kappa;
  }
  Eigen::Matrix2d w = Eigen::Matrix2d::Zero();
  w(0, 0) = noise.encoder_rms_rad * noise.encoder_rms_rad;
  const double t = noise.torque_rms_nm / p.gear_ratio;
  w(1, 1) = t * t;
  // P = A P A' + B W B' by the doubling iteration (converges as rho^(2^k)).
  Eigen::MatrixXd pk = b * w * b.transpose(), ak = a;
  for (int k = 0; k < 60; ++k) {
    const Eigen::MatrixXd next = pk + ak * pk * ak.transpose();
    ak = ak * ak;
    const bool done = (next - pk).norm() <= 1e-14 * next.norm();
    pk = next;
    if (done) break;
  }
  // tau_k = c x_k + d v_k; dtau = tau_k - x_k[kTauPrev] (the last applied).
  Eigen::RowVectorXd dc = c;
  dc[kTauPrev] -= 1.0;
  const double var_tau = (c * pk * c.transpose())(0, 0) + (d * w * d.transpose())(0, 0);
  const double var_dtau = (dc * pk * dc.transpose())(0, 0) + (d * w * d.transpose())(0, 0);
  out.torque_rms_nm = std::sqrt(std::max(0.0, var_tau));
  out.dtorque_rms_nm = std::sqrt(std::max(0.0, var_dtau));
  out.torque_tv_nm_s = std::sqrt(2.0 / kPi) * out.dtorque_rms_nm / p.period_s;
  out.velocity_rms_rad_s = std::sqrt(std::max(0.0, pk(kQdot, kQdot)));
  const int v = p.velocity_source == control::VelocitySource::kEsoX2 ? kX2 : kVelFilt;
  out.law_velocity_rms_rad_s = std::sqrt(std::max(0.0, pk(v, v)));
  return out;
}

}  // namespace mrm::analysis
