// SPDX-License-Identifier: Apache-2.0
// The plant's friction drift (plant_params.h, FrictionDrift): the scale's
// ramp, and a scaled plant against one whose friction parameters are scaled
// by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_bus/plant.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;
const auto kNoContact = [](double, int) { return 0.0; };

PlantParams two_joints() {
  PlantParams p;
  p.n = 2;
  p.joints[1].link_mass_kg = 0.6;
  return p;
}

VecN state(double a, double b) {
  VecN x(2);
  x << a, b;
  return x;
}

// Every friction term of every joint times s, in the parameters themselves.
PlantParams scaled_by_hand(PlantParams p, double s) {
  for (int i = 0; i < p.n; ++i) {
    TrueFriction& f = p.joints[i].friction;
    f.bf_nms_per_rad *= s;
    f.fc_nm *= s;
    f.fs_nm *= s;
    f.fq_amplitude_nm *= s;
  }
  return p;
}

// p without its drift.
PlantParams two_joints_with(PlantParams p) {
  p.friction_drift = FrictionDrift{};
  return p;
}

// Runs `periods` periods from t0 with a fixed torque, from a moving start.
PlantState run(const PlantParams& p, double t0, int periods) {
  Plant plant(p);
  plant.reset(state(0.1, -0.2), state(0.12, -0.05));
  for (int k = 0; k < periods; ++k) plant.advance(state(0.02, -0.01), kH, t0 + k * kH, kNoContact);
  return plant.state();
}

void expect_near(const PlantState& a, const PlantState& b, double tol) {
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.q[i], b.q[i], tol) << "joint " << i + 1;
    EXPECT_NEAR(a.qd[i], b.qd[i], tol) << "joint " << i + 1;
  }
}

TEST(FrictionDrift, ScaleRampsLinearlyThenHolds) {
  FrictionDrift d;
  EXPECT_EQ(d.scale_at(0.0), 1.0);  // defaults: no drift
  EXPECT_EQ(d.scale_at(500.0), 1.0);
  d.friction_scale_start = 0.5;
  d.friction_scale_end = 1.6;
  d.friction_ramp_s = 120.0;
  EXPECT_DOUBLE_EQ(d.scale_at(0.0), 0.5);
  EXPECT_DOUBLE_EQ(d.scale_at(60.0), 1.05);
  EXPECT_DOUBLE_EQ(d.scale_at(120.0), 1.6);
  EXPECT_DOUBLE_EQ(d.scale_at(130.0), 1.6);
}

TEST(FrictionDrift, ConstantScaleIsTheFrictionScaledByHand) {
  for (const auto integrator : {Integrator::kRk4, Integrator::kRosenbrock2}) {
    PlantParams p = two_joints();
    p.integrator = integrator;
    p.substeps_per_cycle = 4;
    const PlantState by_hand = run(scaled_by_hand(p, 1.6), 0.0, 300);
    p.friction_drift.friction_scale_start = p.friction_drift.friction_scale_end = 1.6;
    const PlantState drifted = run(p, 0.0, 300);
    expect_near(drifted, by_hand, 1e-12);
    // And the scale is felt: the unscaled plant moves differently.
    p.friction_drift = FrictionDrift{};
    EXPECT_GT(std::fabs(run(p, 0.0, 300).qd[0] - by_hand.qd[0]), 1e-4);
  }
}

TEST(FrictionDrift, ARampActsWithItsScaleAtEachPeriod) {
  PlantParams p = two_joints();
  p.integrator = Integrator::kRosenbrock2;
  p.substeps_per_cycle = 2;
  p.friction_drift.friction_scale_start = 0.5;
  p.friction_drift.friction_scale_end = 1.5;
  p.friction_drift.friction_ramp_s = 10.0;
  // One period at t = 5 s: the scale is 1.0 there, the plant as it was.
  expect_near(run(p, 5.0, 1), run(two_joints_with(p), 5.0, 1), 0.0);
  // At t = 2.5 s, 0.75.
  expect_near(run(p, 2.5, 1), run(scaled_by_hand(two_joints_with(p), 0.75), 2.5, 1), 1e-15);
}

}  // namespace
}  // namespace mrm::sim
