// SPDX-License-Identifier: Apache-2.0
// friction_compensation.h: the friction feed-forward and its regressor, the
// two robust terms, and the adaptive integral with projection, dead zone and
// anti-windup, against hand-computed values.
#include "firmware/control/friction_compensation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrm::control {
namespace {

// Table 1 estimates (motor side).
const FrictionEstimate kEst{12e-3, 30e-3, 40e-3, 20.0};
constexpr double kVeps = 3e-3;

void ExpectRow(const Row4& y, double y0, double y1, double y2, double y3) {
  EXPECT_DOUBLE_EQ(y[0], y0);
  EXPECT_DOUBLE_EQ(y[1], y1);
  EXPECT_DOUBLE_EQ(y[2], y2);
  EXPECT_NEAR(y[3], y3, 1e-15 * (1.0 + std::fabs(y3)));
}

TEST(FrictionFeedforward, MovingForwardSigmaOne) {
  // v = w = 0.1: sigma = sat(0.1/3e-3) = 1, Stribeck exp(-20 * 0.01) = exp(-0.2).
  const FrictionFeedforward f = friction_feedforward(kEst, 0.1, 0.1, kVeps);
  const double strib = 0.818730753077981859;
  EXPECT_DOUBLE_EQ(f.f_hat, 0.0639492301231192743);          // 12e-3*0.1 + 0.03 + 0.04*strib
  ExpectRow(f.Y, 0.1, 1.0, strib, -3.27492301231192743e-4);  // -0.04*0.01*strib
}

TEST(FrictionFeedforward, ZeroDesiredVelocityHasNoSwitchingPart) {
  // w = 0: sigma = 0, only the viscous part on the measured v remains.
  const FrictionFeedforward f = friction_feedforward(kEst, 0.05, 0.0, kVeps);
  EXPECT_DOUBLE_EQ(f.f_hat, 6e-4);
  ExpectRow(f.Y, 0.05, 0.0, 0.0, 0.0);
}

TEST(FrictionFeedforward, InsideBoundaryLayerSigmaIsLinear) {
  // w = -1.5e-3: sigma = -0.5, Stribeck exp(-20 * 2.25e-6) = exp(-4.5e-5).
  const FrictionFeedforward f = friction_feedforward(kEst, -0.002, -1.5e-3, kVeps);
  EXPECT_DOUBLE_EQ(f.f_hat, -0.0350231000202496963);
  ExpectRow(f.Y, -0.002, -0.5, -0.499977500506242406, 4.49979750455618166e-8);
}

TEST(FrictionFeedforward, MovingBackwardSigmaMinusOne) {
  // v = -0.4, w = -0.5: sigma = -1, Stribeck exp(-20 * 0.25) = exp(-5).
  const FrictionFeedforward f = friction_feedforward(kEst, -0.4, -0.5, kVeps);
  const double strib = 0.00673794699908546710;
  EXPECT_DOUBLE_EQ(f.f_hat, -0.0350695178799634187);           // -4.8e-3 - (0.03 + 0.04*strib)
  ExpectRow(f.Y, -0.4, -1.0, -strib, 6.73794699908546710e-5);  // -0.04*0.25*strib*(-1)
}

TEST(FrictionFeedforward, StribeckFactorUsesDesiredVelocityOnly) {
  // The viscous part follows v, the switching part follows w.
  const FrictionFeedforward a = friction_feedforward(kEst, 0.0, 0.1, kVeps);
  const FrictionFeedforward b = friction_feedforward(kEst, 1.0, 0.1, kVeps);
  EXPECT_DOUBLE_EQ(b.f_hat - a.f_hat, 12e-3);
  EXPECT_EQ(a.Y[2], b.Y[2]);
  EXPECT_EQ(a.Y[3], b.Y[3]);
}

TEST(RobustTerms, SaturatedRobustTerm) {
  // u_u = -rho_f sat(s / eps_f), rho_f = 3e-3, eps_f = 0.02.
  EXPECT_DOUBLE_EQ(saturated_robust_term(0.01, 3e-3, 0.02), -1.5e-3);  // inside
  EXPECT_DOUBLE_EQ(saturated_robust_term(-0.004, 3e-3, 0.02), 6e-4);   // inside
  EXPECT_DOUBLE_EQ(saturated_robust_term(0.05, 3e-3, 0.02), -3e-3);    // outside
  EXPECT_DOUBLE_EQ(saturated_robust_term(-0.05, 3e-3, 0.02), 3e-3);    // outside
  EXPECT_EQ(saturated_robust_term(0.0, 3e-3, 0.02), 0.0);
}

// The regressor of the per-parameter tests, and their element-wise check.
Row4 ExampleRegressor() {
  Row4 y;
  y << 0.1, 1.0, 0.5, -2e-4;
  return y;
}
void ExpectEach(const Vec4& u, const Vec4& want) {
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(u[i], want[i]) << i;
}

TEST(RobustTerms, PerParameterInsideBoundaryLayer) {
  // zeta = Y^T s = [1e-3, 0.01, 5e-3, -2e-6]; u_n = -rho sat(zeta_n / eps).
  const Vec4 u = per_parameter_robust_term(ExampleRegressor(), 0.01, 2.5e-3, 0.02);
  ExpectEach(u, Vec4(-1.25e-4, -1.25e-3, -6.25e-4, 2.5e-7));
}

TEST(RobustTerms, PerParameterOutsideBoundaryLayer) {
  // s = 1: zeta/eps = [5, 50, 25, -0.01] -> the first three saturate.
  const Row4 y = ExampleRegressor();
  const Vec4 u = per_parameter_robust_term(y, 1.0, 2.5e-3, 0.02);
  ExpectEach(u, Vec4(-2.5e-3, -2.5e-3, -2.5e-3, 2.5e-5));
  // Negative s flips every sign; Y u_pv always opposes s.
  const Vec4 n = per_parameter_robust_term(y, -1.0, 2.5e-3, 0.02);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(n[i], -u[i]);
  EXPECT_LT(y.dot(u), 0.0);
  EXPECT_GT(y.dot(n), 0.0);
}

class Adaptation : public ::testing::Test {
 protected:
  void SetUp() override {
    nominal_ << 12e-3, 30e-3, 40e-3, 20.0;
    y_ << 0.1, 1.0, 0.5, -2e-4;
    a_.configure(nominal_, 0.5, 1e-4, 2e-4);
  }
  Vec4 nominal_;
  Row4 y_;
  AdaptiveFrictionIntegral a_;
};

TEST_F(Adaptation, ConfigureSetsBoundsAndZeroState) {
  EXPECT_DOUBLE_EQ(a_.bound()[0], 6e-3);
  EXPECT_DOUBLE_EQ(a_.bound()[1], 15e-3);
  EXPECT_DOUBLE_EQ(a_.bound()[2], 20e-3);
  EXPECT_DOUBLE_EQ(a_.bound()[3], 10.0);
  EXPECT_TRUE(a_.theta().isZero(0.0));
}

TEST_F(Adaptation, OneUpdateByHand) {
  // theta = -h K Y^T s = -1e-3 * 1e-4 * 0.01 * Y = -1e-9 * Y.
  EXPECT_TRUE(a_.update(y_, 0.01, 1e-3, 0));
  EXPECT_DOUBLE_EQ(a_.theta()[0], -1e-10);
  EXPECT_DOUBLE_EQ(a_.theta()[1], -1e-9);
  EXPECT_DOUBLE_EQ(a_.theta()[2], -5e-10);
  EXPECT_DOUBLE_EQ(a_.theta()[3], 2e-13);
  // A second, opposite update returns to zero.
  EXPECT_TRUE(a_.update(y_, -0.01, 1e-3, 0));
  EXPECT_NEAR(a_.theta().cwiseAbs().maxCoeff(), 0.0, 1e-25);
  a_.update(y_, 0.01, 1e-3, 0);
  a_.reset();
  EXPECT_TRUE(a_.theta().isZero(0.0));
}

TEST_F(Adaptation, StopsAtProjectionBoundsAndStays) {
  // Gain 1, Y = [1, 1, 1, 1], s = -1, h = 1e-3: +1e-3 per update per entry.
  a_.configure(nominal_, 0.5, 1.0, 2e-4);
  const Row4 ones = Row4::Ones();
  for (int i = 0; i < 20000; ++i) a_.update(ones, -1.0, 1e-3, 0);
  EXPECT_EQ(a_.theta()[0], 6e-3);
  EXPECT_EQ(a_.theta()[1], 15e-3);
  EXPECT_EQ(a_.theta()[2], 20e-3);
  EXPECT_EQ(a_.theta()[3], 10.0);
  EXPECT_FALSE(a_.update(ones, -1.0, 1e-3, 0));  // nothing changes any more
  EXPECT_EQ(a_.theta()[3], 10.0);
  // The other side.
  for (int i = 0; i < 40000; ++i) a_.update(ones, 1.0, 1e-3, 0);
  EXPECT_EQ(a_.theta()[0], -6e-3);
  EXPECT_EQ(a_.theta()[1], -15e-3);
  EXPECT_EQ(a_.theta()[2], -20e-3);
  EXPECT_EQ(a_.theta()[3], -10.0);
  EXPECT_FALSE(a_.update(ones, 1.0, 1e-3, 0));
}

TEST_F(Adaptation, NoUpdateInsideDeadZone) {
  EXPECT_FALSE(a_.update(y_, 1e-4, 1e-3, 0));
  EXPECT_FALSE(a_.update(y_, -1.9e-4, 1e-3, 0));
  EXPECT_TRUE(a_.theta().isZero(0.0));
  EXPECT_TRUE(a_.update(y_, 2.1e-4, 1e-3, 0));  // just outside
}

TEST_F(Adaptation, AntiWindupPositiveSaturation) {
  // Y theta changes by Y.step = -h K s |Y|^2: s < 0 raises the command.
  EXPECT_FALSE(a_.update(y_, -0.01, 1e-3, +1));  // would deepen +saturation
  EXPECT_TRUE(a_.theta().isZero(0.0));
  EXPECT_TRUE(a_.update(y_, 0.01, 1e-3, +1));  // leaves saturation: applied
  EXPECT_DOUBLE_EQ(a_.theta()[1], -1e-9);
  EXPECT_LT(y_.dot(a_.theta()), 0.0);
}

TEST_F(Adaptation, AntiWindupNegativeSaturation) {
  EXPECT_FALSE(a_.update(y_, 0.01, 1e-3, -1));  // would deepen -saturation
  EXPECT_TRUE(a_.theta().isZero(0.0));
  EXPECT_TRUE(a_.update(y_, -0.01, 1e-3, -1));
  EXPECT_DOUBLE_EQ(a_.theta()[1], 1e-9);
  EXPECT_GT(y_.dot(a_.theta()), 0.0);
}

TEST_F(Adaptation, DoesNotWindUpWhileTorqueIsSaturated) {
  a_.configure(nominal_, 0.5, 1.0, 2e-4);
  for (int i = 0; i < 10000; ++i) {
    EXPECT_FALSE(a_.update(y_, -0.5, 1e-3, +1));
  }
  EXPECT_TRUE(a_.theta().isZero(0.0));
}

}  // namespace
}  // namespace mrm::control
