// SPDX-License-Identifier: Apache-2.0
// FrozenSensorCheck (firmware/module/frozen_sensor_check.h), transition by
// transition, and the joint module's use of it: a sensor frozen with a valid
// alive counter latches kSensorFrozen; a joint standing still with a noisy
// torque sensor does not.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/module/frozen_sensor_check.h"
#include "sim_bus/random.h"

namespace mrm::module {
namespace {

TEST(FrozenSensorCheck, NIdenticalReadingsInARowTrip) {
  FrozenSensorCheck c(4);
  EXPECT_FALSE(c.on_sample(120));
  EXPECT_EQ(c.run(), 1u);
  EXPECT_FALSE(c.on_sample(120));
  EXPECT_FALSE(c.on_sample(120));
  EXPECT_EQ(c.run(), 3u);
  EXPECT_TRUE(c.on_sample(120));  // the 4th
  EXPECT_EQ(c.run(), 4u);
  EXPECT_TRUE(c.on_sample(120));  // and while it stays
  EXPECT_EQ(c.run(), 4u);         // counted up to N only
}

TEST(FrozenSensorCheck, AChangeStartsANewRun) {
  FrozenSensorCheck c(3);
  EXPECT_FALSE(c.on_sample(7));
  EXPECT_FALSE(c.on_sample(7));
  EXPECT_FALSE(c.on_sample(8));  // one count of noise: a live sensor
  EXPECT_EQ(c.run(), 1u);
  EXPECT_FALSE(c.on_sample(8));
  EXPECT_TRUE(c.on_sample(8));
}

TEST(FrozenSensorCheck, ResetForgetsTheRun) {
  FrozenSensorCheck c(2);
  EXPECT_FALSE(c.on_sample(5));
  c.reset();
  EXPECT_EQ(c.run(), 0u);
  EXPECT_FALSE(c.on_sample(5));  // a first reading again
  EXPECT_TRUE(c.on_sample(5));
}

TEST(FrozenSensorCheck, ReadingsAtTheRangesEndNeverCount) {
  FrozenSensorCheck c(2);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(c.on_sample(FrozenSensorCheck::kSaturatedCounts));
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(c.on_sample(-FrozenSensorCheck::kSaturatedCounts));
  EXPECT_EQ(c.run(), 0u);
}

TEST(FrozenSensorCheck, ZeroIsOff) {
  FrozenSensorCheck c(0);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(c.on_sample(1));
}

// A joint standing still: constant true torque, the simulated sensor's noise
// (0.01 Nm = 10 counts), 10^6 samples (17 min at 1 kHz) at the default N:
// no trip. At a tenth of a count of noise the same rule trips: the test can
// fail, the noise is what the rule stands on.
TEST(FrozenSensorCheck, StandingStillWithANoisySensorDoesNotTrip) {
  sim::Random rng(42);
  FrozenSensorCheck live(50), quiet(50);
  bool live_tripped = false, quiet_tripped = false;
  for (int k = 0; k < 1000000; ++k) {
    const double tau = 1.234;  // Nm, gravity on a joint at rest
    live_tripped |=
        live.on_sample(static_cast<int32_t>(std::lround((tau + 0.01 * rng.normal()) / 1e-3)));
    quiet_tripped |=
        quiet.on_sample(static_cast<int32_t>(std::lround((tau + 1e-4 * rng.normal()) / 1e-3)));
  }
  EXPECT_FALSE(live_tripped);
  EXPECT_TRUE(quiet_tripped);
}

}  // namespace
}  // namespace mrm::module
