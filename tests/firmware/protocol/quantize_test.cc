// SPDX-License-Identifier: Apache-2.0
// Quantization: rounding rule, saturation, NaN/inf, idempotence.
#include "firmware/protocol/quantize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/protocol/wire_format.h"

namespace mrm {
namespace {

using namespace wire;

TEST(Quantize, RoundsHalfAwayFromZero) {
  // LSB 1.0 and 0.5 are exact in binary, so the halves are exact halves.
  EXPECT_EQ(quantize(2.5, 1.0, 100).counts, 3);
  EXPECT_EQ(quantize(-2.5, 1.0, 100).counts, -3);
  EXPECT_EQ(quantize(0.5, 1.0, 100).counts, 1);
  EXPECT_EQ(quantize(-0.5, 1.0, 100).counts, -1);
  EXPECT_EQ(quantize(2.4999, 1.0, 100).counts, 2);
  EXPECT_EQ(quantize(0.75, 0.5, 100).counts, 2);
  EXPECT_EQ(quantize(-0.0, 1.0, 100).counts, 0);
  EXPECT_EQ(quantize(2.5, 1.0, 100).status, QuantStatus::kOk);
}

TEST(Quantize, SaturatesSymmetricallyOnlyBeyondTheRange) {
  EXPECT_EQ(quantize(100.4, 1.0, 100).counts, 100);
  EXPECT_EQ(quantize(100.4, 1.0, 100).status, QuantStatus::kOk);
  EXPECT_EQ(quantize(100.5, 1.0, 100).counts, 100);
  EXPECT_EQ(quantize(100.5, 1.0, 100).status, QuantStatus::kSaturated);
  EXPECT_EQ(quantize(-100.5, 1.0, 100).counts, -100);
  EXPECT_EQ(quantize(-100.5, 1.0, 100).status, QuantStatus::kSaturated);
  EXPECT_EQ(quantize(1e308, 1.0, 100).counts, 100);
  EXPECT_EQ(quantize(-1e308, 1e-300, 100).counts, -100);  // huge quotient: no UB
  EXPECT_EQ(quantize_position(64.6).status, QuantStatus::kSaturated);
  EXPECT_EQ(quantize_position(64.6).counts, kPositionMaxCounts);
  EXPECT_EQ(quantize_joint_torque(-33.0).counts, kJointTorqueMinCounts);
  EXPECT_EQ(quantize_motor_torque(0.66).counts, kMotorTorqueMaxCounts);
}

TEST(Quantize, NonFinite) {
  for (double v :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(quantize_position(v).status, QuantStatus::kNotFinite);
    EXPECT_EQ(quantize_position(v).counts, 0);
    EXPECT_EQ(position_to_counts(v), 0);
    EXPECT_EQ(joint_torque_to_counts(v), 0);
    EXPECT_EQ(motor_torque_to_counts(v), 0);
  }
}

TEST(Quantize, MatchesLroundAwayFromHalves) {
  for (int i = -5000; i <= 5000; ++i) {
    const double x = i * 0.00612345;  // within +-30.6 Nm
    EXPECT_EQ(joint_torque_to_counts(x), std::lround(x / kJointTorqueLsbNm));
    EXPECT_EQ(position_to_counts(x * 1e-3), std::lround(x * 1e-3 / kPositionLsbRad));
  }
}

// counts -> physical -> counts is the identity for every representable value,
// so re-quantizing a decoded value (simulator, tools) never drifts.
TEST(Quantize, RoundTripOfEveryCountIsIdentity) {
  for (int32_t c = kPositionMinCounts; c <= kPositionMaxCounts; ++c) {
    ASSERT_EQ(position_to_counts(counts_to_position(c)), c);
  }
  for (int32_t c = kJointTorqueMinCounts; c <= kJointTorqueMaxCounts; ++c) {
    ASSERT_EQ(joint_torque_to_counts(counts_to_joint_torque(c)), c);
  }
  for (int32_t c = kMotorTorqueMinCounts; c <= kMotorTorqueMaxCounts; ++c) {
    ASSERT_EQ(motor_torque_to_counts(counts_to_motor_torque(c)), c);
  }
}

TEST(Quantize, RangesMatchTheSpec) {
  EXPECT_NEAR(counts_to_position(kPositionMaxCounts), 64.59, 0.01);
  EXPECT_DOUBLE_EQ(counts_to_joint_torque(kJointTorqueMaxCounts), 32.767);
  EXPECT_DOUBLE_EQ(counts_to_motor_torque(kMotorTorqueMaxCounts), 0.65534);
}

}  // namespace
}  // namespace mrm
