// SPDX-License-Identifier: Apache-2.0
#include "firmware/protocol/quantize.h"

#include <cmath>

#include "firmware/protocol/wire_format.h"

namespace mrm {

Quantized quantize(double value, double lsb, int32_t max_counts) noexcept {
  Quantized q;
  if (!std::isfinite(value)) {
    q.status = QuantStatus::kNotFinite;
    return q;
  }
  // Round in double first: std::round is exact and half-away-from-zero, and
  // comparing before the int conversion avoids UB for huge values.
  const double r = std::round(value / lsb);
  const double max = static_cast<double>(max_counts);
  if (r > max) {
    q.counts = max_counts;
    q.status = QuantStatus::kSaturated;
  } else if (r < -max) {
    q.counts = -max_counts;
    q.status = QuantStatus::kSaturated;
  } else {
    q.counts = static_cast<int32_t>(r);
  }
  return q;
}

Quantized quantize_position(double rad) noexcept {
  return quantize(rad, wire::kPositionLsbRad, wire::kPositionMaxCounts);
}
Quantized quantize_joint_torque(double nm) noexcept {
  return quantize(nm, wire::kJointTorqueLsbNm, wire::kJointTorqueMaxCounts);
}
Quantized quantize_motor_torque(double nm) noexcept {
  return quantize(nm, wire::kMotorTorqueLsbNm, wire::kMotorTorqueMaxCounts);
}

int32_t position_to_counts(double rad) noexcept { return quantize_position(rad).counts; }
int32_t joint_torque_to_counts(double nm) noexcept { return quantize_joint_torque(nm).counts; }
int32_t motor_torque_to_counts(double nm) noexcept { return quantize_motor_torque(nm).counts; }

double counts_to_position(int32_t counts) noexcept {
  return static_cast<double>(counts) * wire::kPositionLsbRad;
}
double counts_to_joint_torque(int32_t counts) noexcept {
  return static_cast<double>(counts) * wire::kJointTorqueLsbNm;
}
double counts_to_motor_torque(int32_t counts) noexcept {
  return static_cast<double>(counts) * wire::kMotorTorqueLsbNm;
}

}  // namespace mrm
