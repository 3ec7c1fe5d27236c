// SPDX-License-Identifier: Apache-2.0
// The spring sensor's ROS2 step (sim_bus/plant_spring.cc) against RK4 at a fine
// step, open loop, over the stiffness and damping range of real strain-gauge
// sensors behind a harmonic drive (2e3 to 5e4 Nm/rad, damping ratio 0.02 to
// 0.2), on config/family/j2_spring.yaml's plant at its own integrator and
// substeps, the planar path and (joint 2 turned perpendicular) the general one.
// The torque is what a 1 ms controller puts out: held over each period, a
// slow swing through zero velocity (the stiction zone) plus a step every 23 ms
// that rings the spring's mode, the worst case for a step that is not small
// against that mode's period. The arm swings freely under gravity (up to 3.3 rad/s)
// and the steps ring the sensor to +-15-25 Nm.
//
// Tolerances over 0.5 s: angles 5e-4 rad, velocities 0.5 % and the sensed
// torque 1.5 % of the reference's largest magnitude. Measured at the shipped 4
// ROS2 steps a period (printed): angles <= 2.7e-4 rad, velocities <= 0.24 %,
// torque <= 0.58 % planar and 0.90 % on the general path (k 5e4, zeta 0.02,
// the least damped and fastest mode, is the worst). The same step with the
// rigid kinds' gamma = 1 + 1/sqrt 2 is off by 15 % in torque at 4 steps, and
// RK4 at 5 steps by 0.1 % (but RK4 loses stability in the stiction zone below
// 5 steps, and 5 steps of RK4 cost 1.7x 4 of ROS2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "bench_config/bench_loader.h"
#include "sim_bus/plant.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;
constexpr double kPi = 3.14159265358979323846;
constexpr int kReferenceSubsteps = 1000;  // RK4 at 1 us: 1000x below the plant's shortest mode
const auto kNoContact = [](double, int) { return 0.0; };

PlantParams spring_member() {
  BenchConfig bench;
  std::string error;
  EXPECT_TRUE(config::load_bench(MRM_SOURCE_DIR "/config/family/j2_spring.yaml", &bench, &error))
      << error;
  return bench.plant;
}

// The largest gaps over the run between the plant under test and the reference,
// and the reference's ranges they are measured against.
struct Gap {
  double q = 0, qd = 0, theta = 0, thetad = 0, torque = 0;  // max |a - b|
  double qd_range = 0, thetad_range = 0, torque_range = 0;  // max |reference|
};

Gap gap(const PlantParams& p, double seconds) {
  PlantParams fine = p;
  fine.integrator = PlantParams::Integrator::kRk4;
  fine.substeps_per_cycle = kReferenceSubsteps;
  Plant a(fine), b(p);
  const int n = p.n;
  VecN q0 = VecN::Zero(n), tau = VecN::Zero(n);
  for (int i = 0; i < n; ++i) q0[i] = 0.1 * (i + 1);
  a.reset(q0, VecN::Zero(n));
  b.reset(q0, VecN::Zero(n));
  Gap g;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / kH)); ++k) {
    for (int i = 0; i < n; ++i) {
      const double step = ((k / 23) % 2 ? 0.03 : -0.03) / (i + 1);
      tau[i] = 0.08 * std::sin(2.0 * kPi * (k * kH) / 0.25 + i) + step;
    }
    a.advance(tau, kH, k * kH, kNoContact);
    b.advance(tau, kH, k * kH, kNoContact);
    const PlantState& r = a.state();
    const PlantState& s = b.state();
    for (int i = 0; i < n; ++i) {
      g.q = std::fmax(g.q, std::fabs(r.q[i] - s.q[i]));
      g.qd = std::fmax(g.qd, std::fabs(r.qd[i] - s.qd[i]));
      g.theta = std::fmax(g.theta, std::fabs(r.theta[i] - s.theta[i]));
      g.thetad = std::fmax(g.thetad, std::fabs(r.thetad[i] - s.thetad[i]));
      g.torque = std::fmax(g.torque, std::fabs(a.sensor_torque()[i] - b.sensor_torque()[i]));
      g.qd_range = std::fmax(g.qd_range, std::fabs(r.qd[i]));
      g.thetad_range = std::fmax(g.thetad_range, std::fabs(r.thetad[i]));
      g.torque_range = std::fmax(g.torque_range, std::fabs(a.sensor_torque()[i]));
    }
  }
  return g;
}

void expect_close(const PlantParams& p, const char* what) {
  const Gap g = gap(p, 0.5);
  std::printf(
      "%s k %.0e zeta %.2f: q %.2e theta %.2e rad, qd %.2e thetad %.2e rad/s (of %.2f, %.2f), "
      "torque %.2e Nm (of %.3f)\n",
      what, p.spring_stiffness_nm_per_rad, p.spring_damping_ratio, g.q, g.theta, g.qd, g.thetad,
      g.qd_range, g.thetad_range, g.torque, g.torque_range);
  const std::string where = std::string(what) + " k " +
                            std::to_string(p.spring_stiffness_nm_per_rad) + " zeta " +
                            std::to_string(p.spring_damping_ratio);
  EXPECT_LT(g.q, 5e-4) << where;
  EXPECT_LT(g.theta, 5e-4) << where;
  EXPECT_LT(g.qd, 0.005 * g.qd_range) << where;
  EXPECT_LT(g.thetad, 0.005 * g.thetad_range) << where;
  EXPECT_LT(g.torque, 0.015 * g.torque_range) << where;
}

TEST(SpringRosenbrock, AgreesWithFineRk4OverTheSensorRange) {
  PlantParams p = spring_member();
  ASSERT_EQ(p.sensor_model, SensorModel::kSpring);
  ASSERT_EQ(p.integrator, PlantParams::Integrator::kRosenbrock2);
  for (double k : {2e3, 1e4, 5e4}) {
    for (double zeta : {0.02, 0.07, 0.2}) {
      p.spring_stiffness_nm_per_rad = k;
      p.spring_damping_ratio = zeta;
      expect_close(p, "planar");
    }
  }
}

TEST(SpringRosenbrock, AgreesWithFineRk4OnTheGeneralPath) {
  PlantParams p = spring_member();
  p.joints[1].axis = JointAxis::kPerpendicular;
  for (double k : {2e3, 5e4}) {
    p.spring_stiffness_nm_per_rad = k;
    p.spring_damping_ratio = 0.02;
    expect_close(p, "spatial");
  }
}

}  // namespace
}  // namespace mrm::sim
