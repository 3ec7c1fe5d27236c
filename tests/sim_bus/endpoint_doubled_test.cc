// SPDX-License-Identifier: Apache-2.0
// The simulated amplifier and two controllers on one joint (a duplicate node
// id): a second, different valid command for one cycle refuses the joint's
// cycle (torque off, counted as doubled); the same frame again is the alive
// check's (stale), never a second controller.
#include <gtest/gtest.h>

#include "firmware/protocol/codec.h"
#include "sim_bus/sim_endpoint.h"

namespace mrm::sim {
namespace {

CanFrame command(uint32_t cycle, uint8_t alive, double tau) {
  CommandMsg m;
  m.cycle = cycle_byte(cycle);
  m.alive = alive;
  m.motor_torque_nm = tau;
  m.torque_enable = true;
  CanFrame f;
  EXPECT_TRUE(written(encode_command(1, m, &f)));
  return f;
}

TEST(SimEndpointDoubled, TwoDifferentCommandsForOneCycleTurnTheTorqueOff) {
  SimEndpoint e(1, 100, BusFormat::kClassic);
  double tau = -1;
  e.hrt_sync_frame(1);
  e.hrt_on_frame(command(1, 1, 0.01));
  e.hrt_close_cycle(&tau);
  EXPECT_NEAR(tau, 0.01, 2e-5);  // one LSB of the wire
  e.hrt_sync_frame(2);
  e.hrt_on_frame(command(2, 2, 0.01));
  e.hrt_on_frame(command(2, 2, -0.02));  // the other controller, same alive count
  e.hrt_close_cycle(&tau);
  EXPECT_EQ(tau, 0.0);
  EXPECT_EQ(e.counters().doubled, 1u);
  // One command again: the joint drives again.
  e.hrt_sync_frame(3);
  e.hrt_on_frame(command(3, 3, 0.01));
  e.hrt_close_cycle(&tau);
  EXPECT_NE(tau, 0.0);
  EXPECT_EQ(e.counters().doubled, 1u);
}

TEST(SimEndpointDoubled, TheSameFrameAgainIsStaleNotDoubled) {
  SimEndpoint e(1, 100, BusFormat::kClassic);
  double tau = -1;
  e.hrt_sync_frame(1);
  const CanFrame f = command(1, 1, 0.01);
  e.hrt_on_frame(f);
  e.hrt_on_frame(f);  // a bus duplicate, a replay
  e.hrt_close_cycle(&tau);
  EXPECT_NE(tau, 0.0);
  EXPECT_EQ(e.counters().doubled, 0u);
  EXPECT_EQ(e.counters().stale, 1u);
}

}  // namespace
}  // namespace mrm::sim
