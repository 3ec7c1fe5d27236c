// SPDX-License-Identifier: Apache-2.0
// trajectory.h: the paper's section IV trajectory
// q1d = 0.3 sin(pi t / 20) + pi/18 sin(pi t / 10), by hand and by finite
// differences.
#include "firmware/control/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

SineTrajectory PaperJoint1() {
  const SineTerm terms[2] = {{0.3, kPi / 20.0, 0.0}, {kPi / 18.0, kPi / 10.0, 0.0}};
  SineTrajectory t;
  EXPECT_TRUE(t.set(terms, 2, 1.0));
  return t;
}

TEST(SineTrajectory, ByHandAtFiveSeconds) {
  // t = 5: 0.3 sin(pi/4) + pi/18 sin(pi/2); qd = 0.3 pi/20 cos(pi/4) + 0;
  // qdd = -0.3 (pi/20)^2 sin(pi/4) - pi/18 (pi/10)^2.
  const JointReference r = PaperJoint1().evaluate(5.0);
  EXPECT_NEAR(r.q, 0.386664959555397215, 1e-15);
  EXPECT_NEAR(r.qd, 0.0333216220361877469, 1e-15);
  EXPECT_NEAR(r.qdd, -0.0224598574165623931, 1e-15);
}

TEST(SineTrajectory, ByHandAtTwelveAndAHalfSeconds) {
  const JointReference r = PaperJoint1().evaluate(12.5);
  EXPECT_NEAR(r.q, 0.153750444804542520, 1e-15);
  EXPECT_NEAR(r.qd, -0.0568049996723019411, 1e-15);
  EXPECT_NEAR(r.qdd, 0.00534167170821339996, 1e-15);
}

TEST(SineTrajectory, StartsAtZeroWithInitialVelocity) {
  const JointReference r = PaperJoint1().evaluate(0.0);
  EXPECT_EQ(r.q, 0.0);
  EXPECT_NEAR(r.qd, 0.3 * kPi / 20.0 + kPi / 18.0 * kPi / 10.0, 1e-15);
  EXPECT_EQ(r.qdd, 0.0);
}

TEST(SineTrajectory, DerivativesMatchFiniteDifferences) {
  const SineTrajectory traj = PaperJoint1();
  const double d = 1e-4;
  for (double t = 0.0; t <= 40.0; t += 0.7) {
    const JointReference m = traj.evaluate(t - d), c = traj.evaluate(t), p = traj.evaluate(t + d);
    EXPECT_NEAR((p.q - m.q) / (2.0 * d), c.qd, 1e-8) << t;
    EXPECT_NEAR((p.qd - m.qd) / (2.0 * d), c.qdd, 1e-8) << t;
    EXPECT_NEAR((p.q - 2.0 * c.q + m.q) / (d * d), c.qdd, 1e-5) << t;
  }
}

TEST(SineTrajectory, ScaleAndPhase) {
  const SineTerm terms[1] = {{0.2, 2.0, kPi / 2.0}};
  SineTrajectory t;
  ASSERT_TRUE(t.set(terms, 1, 1.5));
  EXPECT_EQ(t.size(), 1);
  EXPECT_DOUBLE_EQ(t.term(0).amplitude_rad, 0.3);
  // 0.3 sin(2t + pi/2) = 0.3 cos(2t) at t = 0: q = 0.3, qd = 0, qdd = -1.2.
  const JointReference r = t.evaluate(0.0);
  EXPECT_DOUBLE_EQ(r.q, 0.3);
  EXPECT_NEAR(r.qd, 0.0, 1e-16);
  EXPECT_DOUBLE_EQ(r.qdd, -1.2);
}

TEST(SineTrajectory, RejectsTooManyTermsAndKeepsOld) {
  SineTrajectory t = PaperJoint1();
  const SineTerm many[5] = {};
  EXPECT_FALSE(t.set(many, 5, 1.0));
  EXPECT_FALSE(t.set(many, -1, 1.0));
  EXPECT_EQ(t.size(), 2);
  EXPECT_NEAR(t.evaluate(5.0).q, 0.386664959555397215, 1e-15);
  EXPECT_TRUE(t.set(many, 0, 1.0));
  EXPECT_EQ(t.evaluate(3.0).q, 0.0);
}

}  // namespace
}  // namespace mrm::control
