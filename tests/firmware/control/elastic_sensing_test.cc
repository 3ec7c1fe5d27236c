// SPDX-License-Identifier: Apache-2.0
// The law's elastic path (elastic_sensing.h): what the ESO observes and what
// the errors are taken on, for each position-sensor arrangement; rigid
// modules untouched.
#include <gtest/gtest.h>

#include "firmware/control/adrc_controller.h"
#include "firmware/control/elastic_sensing.h"

namespace mrm::control {
namespace {

JointControlParams Elastic(PositionSensors s) {
  JointControlParams p;
  p.torque_sensor_stiffness_nm_per_rad = 1e4;
  p.torque_sensor_damping_ratio = 0.07;
  p.position_sensors = s;
  return p;
}

JointMeasurement Sample(double q, double tau_s, double theta, bool has_theta) {
  JointMeasurement m;
  m.q_rad = q;
  m.tau_sensor_nm = tau_s;
  m.theta_rad = theta;
  m.has_theta = has_theta;
  return m;
}

TEST(ElasticSensing, RigidDeclarationIsTheLinkAngle) {
  ElasticSensing e;
  e.configure(JointControlParams{});
  EXPECT_FALSE(e.elastic());
  const JointMeasurement m = Sample(0.3, 7.0, 0.5, true);
  e.reset(m);
  const JointPositions at = e.hrt_update(m, false);
  EXPECT_EQ(at.rotor, 0.3);
  EXPECT_EQ(at.position, 0.3);
}

// Link encoder only: the rotor is reconstructed from the declared stiffness,
// theta = q + tau_s / Ks; a constant deflection is no position error.
TEST(ElasticSensing, LinkOnlyReconstructsTheRotorAndRemovesTheStaticDeflection) {
  ElasticSensing e;
  e.configure(Elastic(PositionSensors::kLink));
  const JointMeasurement m = Sample(0.3, 7.0, 0.0, false);
  e.reset(Sample(0.3, 0.0, 0.0, false));  // deflection 0 at the start
  JointPositions at = e.hrt_update(m, false);
  EXPECT_DOUBLE_EQ(at.rotor, 0.3 + 7e-4);
  EXPECT_GT(at.position, 0.3 + 6e-4);  // a step of deflection passes at first
  for (int k = 0; k < 5000; ++k) at = e.hrt_update(m, false);
  EXPECT_NEAR(at.position, 0.3, 1e-12);  // then the low-pass takes it out
}

TEST(ElasticSensing, MotorEncoderIsTheRotorAngle) {
  ElasticSensing e;
  e.configure(Elastic(PositionSensors::kMotor));
  const JointMeasurement m = Sample(0.3, 7.0, 0.3008, true);
  e.reset(m);
  const JointPositions at = e.hrt_update(m, false);
  EXPECT_EQ(at.rotor, 0.3008);
  EXPECT_NEAR(at.position, 0.3008 - 7e-4, 1e-15);  // the deflection from tau_s / Ks
  // A module that declares a motor encoder but whose sample has none
  // falls back on the reconstruction.
  const JointPositions none = e.hrt_update(Sample(0.3, 7.0, 0.0, false), false);
  EXPECT_DOUBLE_EQ(none.rotor, 0.3 + 7e-4);
}

// Both encoders: the deflection is measured (theta - q), not inferred from
// the declared stiffness; the position converges on the link angle.
TEST(ElasticSensing, BothEncodersMeasureTheDeflection) {
  ElasticSensing e;
  e.configure(Elastic(PositionSensors::kBoth));
  const JointMeasurement m = Sample(0.3, 9.0, 0.3008, true);  // tau_s/Ks would say 9e-4
  e.reset(m);
  const JointPositions at = e.hrt_update(m, false);
  EXPECT_EQ(at.rotor, 0.3008);
  EXPECT_NEAR(at.position, 0.3, 1e-15);
}

// The start rule: while starting the low-pass follows the sample.
TEST(ElasticSensing, StartingFollowsTheDeflectionAtOnce) {
  ElasticSensing e;
  e.configure(Elastic(PositionSensors::kLink));
  e.reset(Sample(0.3, 0.0, 0.0, false));
  const JointPositions at = e.hrt_update(Sample(0.3, 7.0, 0.0, false), true);
  EXPECT_NEAR(at.position, 0.3, 1e-15);
}

// The ADRC law with an elastic declaration observes the rotor: at rest
// under a constant deflection its ESO settles on theta, its error on q.
TEST(ElasticSensing, AdrcObservesTheRotor) {
  JointControlParams p = Elastic(PositionSensors::kMotor);
  AdrcController law(p);
  const JointMeasurement m = Sample(0.3, 7.0, 0.3007, true);
  const JointReference r{0.3, 0.0, 0.0};
  law.reset(m, r);
  ControlOutput out;
  for (int k = 0; k < 3000; ++k) out = law.hrt_step(m, r);
  EXPECT_NEAR(out.x1, 0.3007, 1e-6);
  EXPECT_NEAR(out.e, 0.0, 1e-9);
  // The same with the rigid declaration: the ESO is on q.
  AdrcController rigid{JointControlParams{}};
  rigid.reset(m, r);
  for (int k = 0; k < 3000; ++k) out = rigid.hrt_step(m, r);
  EXPECT_NEAR(out.x1, 0.3, 1e-6);
}

}  // namespace
}  // namespace mrm::control
