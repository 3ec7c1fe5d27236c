// SPDX-License-Identifier: Apache-2.0
// The yielding policy's state machine on a scripted contact report: off it
// is the law bit for bit; on it enters over yield_enter_s, holds compliant,
// waits yield_hold_s of quiet and ramps back without a step in torque.
#include "firmware/interaction/yield_policy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mrm::interaction {
namespace {

ContactReport contact(double torque_nm, uint32_t quiet) {
  ContactReport c;
  c.active = true;
  c.in_lobe = quiet == 0;
  c.klass = ContactClass::kTap;
  c.torque_nm = torque_nm;
  c.quiet_cycles = quiet;
  return c;
}

TEST(YieldPolicy, OffIsTheLaw) {
  YieldPolicy y;
  y.configure(InteractionParams{}, control::JointControlParams{});
  EXPECT_FALSE(y.enabled());
  for (int k = 0; k < 100; ++k) EXPECT_EQ(y.hrt_step(contact(10.0, 0), 0.123, 1.0, 0.0), 0.123);
  EXPECT_EQ(y.state(), YieldState::kFollowing);
}

TEST(YieldPolicy, EntersHoldsAndRampsBack) {
  InteractionParams ip;
  ip.yield_enable = 1.0;
  const control::JointControlParams cp;  // h 1 ms, tau_max 0.5, gamma 100: trigger 1 Nm
  YieldPolicy y;
  y.configure(ip, cp);
  const double law = 0.2, v = 0.0;
  for (int k = 0; k < 2000; ++k) EXPECT_EQ(y.hrt_step(ContactReport{}, law, v, 0.0), law);
  // Below the bound: nothing.
  EXPECT_EQ(y.hrt_step(contact(0.5, 0), 0.3, v, 0.0), 0.3);
  EXPECT_EQ(y.state(), YieldState::kFollowing);
  // Above it: the ramp in, from the law's torque toward the held one (0.2),
  // while the law pushes back against the contact (-0.4).
  double prev = y.hrt_step(contact(2.0, 0), -0.4, v, 0.0);
  EXPECT_EQ(y.state(), YieldState::kEntering);
  const int enter = static_cast<int>(ip.yield_enter_s / cp.period_s);
  double max_step = 0.0;
  for (int k = 1; k < enter + 5; ++k) {
    const double tau = y.hrt_step(contact(2.0, 0), -0.4, v, 0.0);
    max_step = std::fmax(max_step, std::fabs(tau - prev));
    prev = tau;
  }
  EXPECT_EQ(y.state(), YieldState::kHolding);
  EXPECT_NEAR(prev, law, 1e-3) << "holding: the torque from before the onset";
  EXPECT_LT(max_step, 0.6 * 1.5 / enter * 1.6) << "no step entering";
  // A soft spring and damper on the tracking error while holding.
  const double soft = y.hrt_step(contact(2.0, 0), -0.4, 0.1, 0.2);
  EXPECT_NEAR(soft,
              law - cp.tau_max_nm * (ip.yield_stiffness_frac * 0.1 + ip.yield_damping_frac * 0.2),
              1e-3);
  // Quiet, but not for yield_hold_s yet: still holding.
  const uint32_t hold = static_cast<uint32_t>(ip.yield_hold_s / cp.period_s);
  y.hrt_step(contact(0.0, hold - 1), -0.1, v, 0.0);
  EXPECT_EQ(y.state(), YieldState::kHolding);
  // Released: back to the law over yield_release_s without a step.
  ContactReport quiet = contact(0.0, hold);
  prev = y.hrt_step(quiet, -0.1, v, 0.0);
  EXPECT_EQ(y.state(), YieldState::kReleasing);
  const int release = static_cast<int>(ip.yield_release_s / cp.period_s);
  max_step = 0.0;
  for (int k = 1; k < release + 5; ++k) {
    ++quiet.quiet_cycles;
    const double tau = y.hrt_step(quiet, -0.1, v, 0.0);
    max_step = std::fmax(max_step, std::fabs(tau - prev));
    prev = tau;
  }
  EXPECT_EQ(y.state(), YieldState::kFollowing);
  EXPECT_EQ(prev, -0.1);
  EXPECT_LT(max_step, 1.5 * 0.3 / release * 1.6) << "no step releasing";
}

TEST(YieldPolicy, BeatingTriggersAtAnyTorque) {
  InteractionParams ip;
  ip.yield_enable = 1.0;
  YieldPolicy y;
  y.configure(ip, control::JointControlParams{});
  ContactReport c = contact(0.1, 0);
  c.klass = ContactClass::kBeating;
  y.hrt_step(c, 0.0, 0.0, 0.0);
  EXPECT_EQ(y.state(), YieldState::kEntering);
}

TEST(YieldPolicy, ANewContactWhileReleasingEntersAgain) {
  InteractionParams ip;
  ip.yield_enable = 1.0;
  const control::JointControlParams cp;
  YieldPolicy y;
  y.configure(ip, cp);
  for (int k = 0; k < 100; ++k) y.hrt_step(contact(2.0, 0), 0.0, 0.0, 0.0);
  const uint32_t hold = static_cast<uint32_t>(ip.yield_hold_s / cp.period_s);
  for (uint32_t k = 0; k < 100; ++k) y.hrt_step(contact(0.0, hold + k), 0.0, 0.0, 0.0);
  EXPECT_EQ(y.state(), YieldState::kReleasing);
  const double w = y.weight();
  y.hrt_step(contact(2.0, 0), 0.0, 0.0, 0.0);
  EXPECT_EQ(y.state(), YieldState::kEntering);
  EXPECT_GT(y.weight(), w) << "from where the release ramp was";
}

TEST(YieldPolicy, ANeverEndingContactIsBounded) {
  InteractionParams ip;
  ip.yield_enable = 1.0;
  ip.yield_max_s = 0.5;
  const control::JointControlParams cp;
  YieldPolicy y;
  y.configure(ip, cp);
  const int bound = static_cast<int>(ip.yield_max_s / cp.period_s);
  int steps = 0;
  while (y.state() != YieldState::kReleasing && steps < 10 * bound) {
    y.hrt_step(contact(2.0, 0), 0.0, 0.0, 0.0);
    ++steps;
  }
  EXPECT_NEAR(steps, bound, 1) << "released after yield_max_s";
  for (int k = 0; k < 2000; ++k) y.hrt_step(contact(2.0, 0), 0.0, 0.0, 0.0);
  EXPECT_EQ(y.state(), YieldState::kFollowing) << "no new yield in the same episode";
  y.hrt_step(ContactReport{}, 0.0, 0.0, 0.0);  // the episode ended
  y.hrt_step(contact(2.0, 0), 0.0, 0.0, 0.0);
  EXPECT_EQ(y.state(), YieldState::kEntering);
}

}  // namespace
}  // namespace mrm::interaction
