// SPDX-License-Identifier: Apache-2.0
// The elastic joint's linear loop (elastic_loop_model.h) against the
// firmware law's elastic path, and what it says over the module range
// (docs/loop-analysis.md, the elastic joint).
#include <gtest/gtest.h>

#include <cmath>

#include <string>

#include "bench_config/bench_loader.h"
#include "firmware/control/adrc_controller.h"
#include "loop_analysis/elastic_loop_model.h"

namespace mrm::analysis {
namespace {

// Rotor and link coupled by the spring, integrated independently of the
// model (RK4, 400 substeps per period), friction f0 + c (theta' - w).
struct ElasticJoint {
  double m, jm, gamma, ks, ds, c, f0, w;
  double x[4] = {0, 0, 0, 0};  // q, q', theta, theta'
  void deriv(const double* s, double tau, double* d) const {
    const double ts = ks * (s[2] - s[0]) + ds * (s[3] - s[1]);
    d[0] = s[1];
    d[1] = ts / m;
    d[2] = s[3];
    d[3] = (gamma * (tau - f0 - c * (s[3] - w)) - ts) / jm;
  }
  void advance(double tau, double h) {
    const int steps = 400;
    const double dt = h / steps;
    for (int i = 0; i < steps; ++i) {
      double k[4][4], s[4];
      deriv(x, tau, k[0]);
      for (int j = 0; j < 4; ++j) s[j] = x[j] + 0.5 * dt * k[0][j];
      deriv(s, tau, k[1]);
      for (int j = 0; j < 4; ++j) s[j] = x[j] + 0.5 * dt * k[1][j];
      deriv(s, tau, k[2]);
      for (int j = 0; j < 4; ++j) s[j] = x[j] + dt * k[2][j];
      deriv(s, tau, k[3]);
      for (int j = 0; j < 4; ++j)
        x[j] += dt / 6.0 * (k[0][j] + 2 * k[1][j] + 2 * k[2][j] + k[3][j]);
    }
  }
  control::JointMeasurement sample() const {
    control::JointMeasurement s;
    s.q_rad = x[0];
    s.tau_sensor_nm = ks * (x[2] - x[0]) + ds * (x[3] - x[1]);
    s.theta_rad = x[2];
    s.has_theta = true;
    return s;
  }
};

control::JointControlParams ElasticParams(control::PositionSensors s, double ks, double zeta) {
  control::JointControlParams p;
  p.eso_ramp_s = 0.0;
  p.adapt_gain = 0.0;
  p.torque_fb_start_s = 0.0;
  p.torque_sensor_stiffness_nm_per_rad = ks;
  p.torque_sensor_damping_ratio = zeta;
  p.position_sensors = s;
  return p;
}

// The firmware around the integrated joint, with and without a velocity
// kick of the link; the difference against the model's response to the same
// kick, relative to the response's peak.
double FirmwareVsModel(const control::JointControlParams& p, const ElasticPoint& at) {
  const double jm = p.rotor_inertia_kgm2 * p.gear_ratio * p.gear_ratio;
  const double w = at.loop.velocity_rad_s, h = p.period_s;
  const double sigma = std::clamp(w / p.friction_v_eps_rad_s, -1.0, 1.0);
  const double f0 = p.bf_hat_nms_per_rad * w +
                    (p.fc_hat_nm + p.fs_hat_nm * std::exp(-p.ftau_hat_s2_per_rad2 * w * w)) * sigma;
  const double ks = at.stiffness_nm_per_rad, ds = 2.0 * at.damping_ratio * std::sqrt(ks * jm);
  const double kick = 1e-5;
  constexpr int kKick = 300, kLen = 700;
  double e_run[2][kLen];
  for (int run = 0; run < 2; ++run) {
    control::AdrcController law(p);
    ElasticJoint joint{at.loop.carried_inertia_ratio * jm,
                       jm,
                       p.gear_ratio,
                       ks,
                       ds,
                       at.loop.friction_slope_nms,
                       f0,
                       w};
    joint.x[0] = joint.x[2] = 0.3;
    joint.x[1] = joint.x[3] = w;
    law.reset(joint.sample(), {0.3, w, 0.0});
    for (int k = 0; k < kLen; ++k) {
      if (run == 1 && k == kKick) joint.x[1] += kick;
      const control::ControlOutput out = law.hrt_step(joint.sample(), {0.3 + w * k * h, w, 0.0});
      e_run[run][k] = joint.x[0] - (0.3 + w * k * h);  // the true link error
      joint.advance(out.tau_applied_nm, h);
    }
  }
  ElasticVector x = ElasticVector::Zero();
  x[kEqdot] = kick;
  double worst = 0.0, peak = 0.0;
  for (int k = kKick; k < kLen; ++k) {
    const double response = e_run[1][k] - e_run[0][k];
    worst = std::max(worst, std::fabs(response - x[kEq]));
    peak = std::max(peak, std::fabs(x[kEq]));
    x = elastic_step(p, at, x);
  }
  EXPECT_GT(peak, 1e-9);
  return worst / peak;
}

TEST(ElasticModel, MatchesTheFirmwareLaw) {
  for (auto s : {control::PositionSensors::kLink, control::PositionSensors::kMotor,
                 control::PositionSensors::kBoth}) {
    for (double ks : {3e3, 1e4, 5e4}) {
      const control::JointControlParams p = ElasticParams(s, ks, 0.07);
      for (double ratio : {0.5, 1.25, 10.0}) {
        for (double c : {-0.15, 0.013}) {
          const ElasticPoint at{{ratio, c, 0.1}, ks, 0.07};
          EXPECT_LT(FirmwareVsModel(p, at), 2e-3)
              << to_string(s) << " Ks " << ks << " M/Jm " << ratio << " c " << c;
        }
      }
    }
  }
}

// The bench's spring module (1e4 Nm/rad, damping ratio 0.07) is stable on
// every arm up to 10 Jm carried, the whole friction range, with the true
// sensor +-20 % off its declaration when a motor encoder measures the rotor,
// +-10 % when the link encoder alone must reconstruct it (at -20 % the
// link-only reconstruction loses it: 1.02 at M/Jm 0.9).
TEST(ElasticModel, BenchSpringModuleIsStableOnTheBenchRange) {
  for (auto s : {control::PositionSensors::kLink, control::PositionSensors::kMotor,
                 control::PositionSensors::kBoth}) {
    control::JointControlParams p = ElasticParams(s, 1e4, 0.07);
    ElasticRange r;
    r.family.max_inertia_ratio = 10.0;
    r.declaration_error = s == control::PositionSensors::kLink ? 0.1 : 0.2;
    const ElasticWorstCase wc = elastic_worst_case(p, r);
    EXPECT_LE(wc.spectral_radius, kMaxSpectralRadius)
        << to_string(s) << " at M/Jm " << wc.at_radius.loop.carried_inertia_ratio << " Ks "
        << wc.at_radius.stiffness_nm_per_rad << " zeta " << wc.at_radius.damping_ratio;
  }
}

// The largest link-side inertia joint 1 carries, over Im gamma^2: the arm
// stretched out (every link at its farthest from the axis, whatever the axes).
double joint1_carried_ratio(const sim::PlantParams& plant) {
  double arm = 0.0, carried = 0.0;
  for (int k = 0; k < plant.n; ++k) {
    const sim::JointPlantParams& j = plant.joints[k];
    carried += j.link_inertia_kgm2 + j.link_mass_kg * (arm + j.link_com_m) * (arm + j.link_com_m);
    arm += j.link_length_m;
  }
  const sim::JointPlantParams& j1 = plant.joints[0];
  return carried / (j1.rotor_inertia_kgm2 * j1.gear_ratio * j1.gear_ratio);
}

// The family's elastic members that measure the rotor (motor encoder, or
// both): stable over their own arm's carried inertia, the friction range and
// the true sensor +-20 % off the declaration (docs/loop-analysis.md, the table
// per member). Their least damping (0.02-0.04, the stiction-zone ring) is
// under the rigid check's 0.05: why the loader does not enforce it.
TEST(ElasticModel, MotorEncoderMembersAreStableOnTheirOwnArms) {
  for (const char* member :
       {"j3_spring_motor", "j3_spring_soft_heavy", "j5_spring_spatial", "j7_spring_spatial"}) {
    SCOPED_TRACE(member);
    sim::BenchConfig c;
    std::string error;
    const std::string path = std::string(MRM_SOURCE_DIR "/config/family/") + member + ".yaml";
    ASSERT_TRUE(config::load_bench(path, &c, &error)) << error;
    const control::JointControlParams& p = c.control.at("one")[0];
    ASSERT_TRUE(control::is_elastic(p));
    ASSERT_NE(p.position_sensors, control::PositionSensors::kLink);
    ElasticRange r;
    r.family.max_inertia_ratio = joint1_carried_ratio(c.plant);
    const ElasticWorstCase wc = elastic_worst_case(p, r);
    EXPECT_LE(wc.spectral_radius, kMaxSpectralRadius)
        << "up to M/Jm " << r.family.max_inertia_ratio << ": at M/Jm "
        << wc.at_radius.loop.carried_inertia_ratio << " Ks " << wc.at_radius.stiffness_nm_per_rad;
    EXPECT_GT(wc.min_damping, 0.0) << wc.min_damping_hz << " Hz";
  }
}

}  // namespace
}  // namespace mrm::analysis
