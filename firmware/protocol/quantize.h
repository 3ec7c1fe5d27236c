// SPDX-License-Identifier: Apache-2.0
// Quantization between physical values and wire counts.
//
// The in-process simulator calls these same functions, so a run over the bus
// and an in-process run see bit-identical values. Rules:
//  * counts = round_half_away_from_zero(value / LSB), computed as std::round of
//    one IEEE division (no reciprocal multiply, no fast-math), so it is
//    deterministic on every IEEE-754 target;
//  * a value beyond the symmetric range saturates at +-max counts (never wraps)
//    and reports kSaturated; the most negative raw value is reserved/invalid;
//  * NaN or inf gives kNotFinite and counts = 0 (the encoders refuse to build a
//    frame in that case; the plain *_to_counts helpers return 0);
//  * physical = counts * LSB.
#pragma once

#include <cstdint>

namespace mrm {

enum class QuantStatus : uint8_t { kOk = 0, kSaturated, kNotFinite };

struct Quantized {
  int32_t counts = 0;
  QuantStatus status = QuantStatus::kOk;
};

// Generic: symmetric range [-max_counts, +max_counts].
Quantized quantize(double value, double lsb, int32_t max_counts) noexcept;

Quantized quantize_position(double rad) noexcept;
Quantized quantize_joint_torque(double nm) noexcept;
Quantized quantize_motor_torque(double nm) noexcept;

// Saturating shorthands (NaN/inf -> 0); use quantize_* where the status matters.
int32_t position_to_counts(double rad) noexcept;
int32_t joint_torque_to_counts(double nm) noexcept;
int32_t motor_torque_to_counts(double nm) noexcept;

double counts_to_position(int32_t counts) noexcept;      // rad
double counts_to_joint_torque(int32_t counts) noexcept;  // Nm
double counts_to_motor_torque(int32_t counts) noexcept;  // Nm

}  // namespace mrm
