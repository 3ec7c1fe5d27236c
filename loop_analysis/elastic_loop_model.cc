// SPDX-License-Identifier: Apache-2.0
#include "loop_analysis/elastic_loop_model.h"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "firmware/control/math.h"

namespace mrm::analysis {

namespace {

// A link flange is never massless: "no carried inertia" is 1 % of the rotor's.
constexpr double kMinCarriedRatio = 0.01;

using Plant4 = Eigen::Matrix<double, 4, 4>;
using Plant4x1 = Eigen::Matrix<double, 4, 1>;

// Exact zero-order hold of [q, q', theta, theta'] under the held motor torque:
//   M q''      = Ks (theta - q) + Ds (theta' - q')
//   Jm theta'' = gamma (tau - c theta') - Ks (theta - q) - Ds (theta' - q').
void plant_zoh(double m, double jm, double gamma, double ks, double ds, double c, double h,
               Plant4* ad, Plant4x1* bd) {
  Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
  a(0, 1) = 1.0;
  a(1, 0) = -ks / m;
  a(1, 1) = -ds / m;
  a(1, 2) = ks / m;
  a(1, 3) = ds / m;
  a(2, 3) = 1.0;
  a(3, 0) = ks / jm;
  a(3, 1) = ds / jm;
  a(3, 2) = -ks / jm;
  a(3, 3) = -(ds + gamma * c) / jm;
  a(3, 4) = gamma / jm;
  const Eigen::Matrix<double, 5, 5> e = (a * h).exp();
  *ad = e.topLeftCorner<4, 4>();
  *bd = e.topRightCorner<4, 1>();
}

}  // namespace

ElasticVector elastic_step(const control::JointControlParams& p, const ElasticPoint& at,
                           const ElasticVector& x, double* tau_out) {
  const double h = p.period_s, gamma = p.gear_ratio;
  const double jm = p.rotor_inertia_kgm2 * gamma * gamma;
  const double m = std::max(at.loop.carried_inertia_ratio, kMinCarriedRatio) * jm;
  const double ks = at.stiffness_nm_per_rad;
  const double ds = 2.0 * at.damping_ratio * std::sqrt(ks * jm);
  const double c = at.loop.friction_slope_nms;
  ElasticVector n = ElasticVector::Zero();

  // The samples at the interval's end: link encoder, motor encoder, torque.
  const double q = x[kEq], th = x[kEth];
  const double tau_s = ks * (th - q) + ds * (x[kEthdot] - x[kEqdot]);  // link side
  const double tau_sensed = tau_s / gamma;
  // The law's elastic sensing (elastic_sensing.h), from the DECLARED Ks.
  const double ks_hat = p.torque_sensor_stiffness_nm_per_rad;
  const bool motor = p.position_sensors != control::PositionSensors::kLink;
  const bool both = p.position_sensors == control::PositionSensors::kBoth;
  const double rotor = motor ? th : q + tau_s / ks_hat;
  const double d = both ? th - q : tau_s / ks_hat;
  const double lp_a = control::first_order_lowpass_gain(p.torque_fb_lowpass_hz, h);
  const double d_lp = x[kEDeflLp] + lp_a * (d - x[kEDeflLp]);
  const double pos = rotor - d_lp;

  // The law (adrc_controller.cc, same order).
  const double j = p.rotor_inertia_kgm2 * gamma, b0 = 1.0 / j;
  double x2 = x[kEX2];
  const double x1 = x[kEX1], x3 = x[kEX3];
  x2 += -h * b0 * (tau_sensed - x[kETauSensedPrev]);
  const double alpha_f = control::first_order_lowpass_gain(p.velocity_filter_hz, h);
  const double v_f = x[kEVelFilt] + alpha_f * ((pos - x[kEPPrev]) / h - x[kEVelFilt]);
  const double v = (p.velocity_source == control::VelocitySource::kEsoX2) ? x2 : v_f;
  n[kETorqueLp] = x[kETorqueLp] + lp_a * (tau_sensed - x[kETorqueLp]);
  const double direct = p.torque_fb_direct_share;
  const double tau = law_command(p, at.loop.velocity_rad_s, pos, v,
                                 direct * tau_sensed + (1.0 - direct) * n[kETorqueLp], x3);
  // The ESO observes the rotor, under the whole sensed torque.
  const double eso[3] = {x1, x2, x3};
  const double u_e = b0 * (tau - tau_sensed - p.bf_hat_nms_per_rad * v);
  eso_next(eso, rotor - x1, u_e, p.eso_omega0_rad_s, h, &n[kEX1]);
  n[kEDeflLp] = d_lp;
  n[kEPPrev] = pos;
  n[kEVelFilt] = v_f;
  n[kETauSensedPrev] = tau_sensed;
  n[kETauPrev] = tau;

  Plant4 ad;
  Plant4x1 bd;
  plant_zoh(m, jm, gamma, ks, ds, c, h, &ad, &bd);
  const Plant4x1 xp(x[kEq], x[kEqdot], x[kEth], x[kEthdot]);
  const Plant4x1 np = ad * xp + bd * tau;
  n[kEq] = np[0];
  n[kEqdot] = np[1];
  n[kEth] = np[2];
  n[kEthdot] = np[3];
  if (tau_out) *tau_out = tau;
  return n;
}

ElasticMatrix elastic_matrix(const control::JointControlParams& p, const ElasticPoint& at) {
  ElasticMatrix a;
  for (int i = 0; i < kElasticStates; ++i) a.col(i) = elastic_step(p, at, ElasticVector::Unit(i));
  return a;
}

Spectrum elastic_spectrum(const control::JointControlParams& p, const ElasticPoint& at) {
  return spectrum_of(elastic_matrix(p, at), p.period_s);
}

std::vector<ElasticPoint> elastic_grid(const control::JointControlParams& p,
                                       const ElasticRange& r) {
  std::vector<ElasticPoint> grid;
  const double ks = p.torque_sensor_stiffness_nm_per_rad, zeta = p.torque_sensor_damping_ratio;
  const double e = r.declaration_error;
  for (const LoopPoint& at : family_grid(p, r.family)) {
    for (double kf : {1.0 - e, 1.0, 1.0 + e}) {
      for (double zf : {1.0 - e, 1.0 + e}) grid.push_back({at, kf * ks, zf * zeta});
    }
  }
  return grid;
}

ElasticWorstCase elastic_worst_case(const control::JointControlParams& p, const ElasticRange& r) {
  return worst_over(elastic_grid(p, r),
                    [&](const ElasticPoint& at) { return elastic_spectrum(p, at); });
}

}  // namespace mrm::analysis
