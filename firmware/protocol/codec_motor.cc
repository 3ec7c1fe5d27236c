// SPDX-License-Identifier: Apache-2.0
// MOTOR: the motor encoder of a module that has one (wire_table.h).
#include "firmware/protocol/codec.h"
#include "firmware/protocol/codec_fields.h"
#include "firmware/protocol/quantize.h"

namespace mrm {
using namespace codec_detail;  // NOLINT: the codec's own internals

namespace {
constexpr double kMotorLsbRad = signal("MOTOR", "MotorPosition").lsb;
constexpr int32_t kMotorMaxCounts = static_cast<int32_t>(signal("MOTOR", "MotorPosition").max_raw);
// Byte 4 carries the alive counter in its low nibble; the rest is reserved.
constexpr uint8_t kMotorReserved = static_cast<uint8_t>(~mask_of("MOTOR", "AliveCounter"));
}  // namespace

EncodeResult encode_motor(uint8_t node, const MotorMsg& in, CanFrame* out, BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (in.alive > kAliveMax) return EncodeResult::kBadField;
  const Quantized th = quantize(in.theta_rad, kMotorLsbRad, kMotorMaxCounts);
  if (th.status == QuantStatus::kNotFinite) return EncodeResult::kNotFinite;
  CanFrame f = begin(motor_id(node), kMotor, fmt);
  put(f.data, kMotorPosition, th.counts);
  put(f.data, kMotorCycle, in.cycle);
  put(f.data, kMotorAlive, in.alive);
  seal(&f, kMotorCrcByte);
  return finish(f, th.status == QuantStatus::kSaturated, out);
}

DecodeResult decode_motor(const CanFrame& f, uint8_t node, MotorMsg* out, BusFormat fmt) noexcept {
  const DecodeResult r = check_node_frame(f, kMotor, node, fmt);
  if (r != DecodeResult::kOk) return r;
  if (!crc_ok(f, kMotorCrcByte)) return DecodeResult::kBadCrc;
  const int32_t th = static_cast<int32_t>(get(f.data, kMotorPosition));
  if (th < -kMotorMaxCounts || (f.data[kMotorAlive.byte] & kMotorReserved)) {
    return DecodeResult::kBadField;
  }
  out->theta_rad = static_cast<double>(th) * kMotorLsbRad;
  out->cycle = static_cast<uint8_t>(get(f.data, kMotorCycle));
  out->alive = get(f.data, kMotorAlive);
  return DecodeResult::kOk;
}

}  // namespace mrm
