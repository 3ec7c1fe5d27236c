// SPDX-License-Identifier: Apache-2.0
// The CONTACT frame (the joint's contact monitor): round trip of every
// field, saturation of the peak, duration and pulses, the reserved bits,
// the class range and the CRC.
#include <gtest/gtest.h>

#include <limits>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"

namespace mrm {
namespace {

TEST(ContactCodec, RoundTrip) {
  for (uint8_t node : {1, 7, 63}) {
    for (BusFormat fmt : {BusFormat::kClassic, BusFormat::kFd}) {
      ContactMsg in;
      in.klass = 3;
      in.active = true;
      in.episode = 201;
      in.peak_torque_nm = -1.234;
      in.duration_cycles = 4321;
      in.pulses = 9;
      in.alive = 15;
      CanFrame f;
      ASSERT_EQ(encode_contact(node, in, &f, fmt), EncodeResult::kOk);
      EXPECT_EQ(f.id, 0x480u + node);
      EXPECT_EQ(f.len, 8);
      EXPECT_EQ(classify(f.id).type, MessageType::kContact);
      EXPECT_EQ(classify(f.id).node, node);
      ContactMsg out;
      ASSERT_EQ(decode_contact(f, node, &out, fmt), DecodeResult::kOk);
      EXPECT_EQ(out.klass, 3);
      EXPECT_TRUE(out.active);
      EXPECT_EQ(out.episode, 201);
      EXPECT_DOUBLE_EQ(out.peak_torque_nm, -123 * 0.01);
      EXPECT_EQ(out.duration_cycles, 4321u);
      EXPECT_EQ(out.pulses, 9);
      EXPECT_EQ(out.alive, 15);
    }
  }
}

TEST(ContactCodec, SaturatesWhatDoesNotFit) {
  ContactMsg in;
  in.peak_torque_nm = 1e4;
  in.duration_cycles = 100000;
  in.pulses = 40;
  CanFrame f;
  EXPECT_EQ(encode_contact(2, in, &f), EncodeResult::kSaturated);
  ContactMsg out;
  ASSERT_EQ(decode_contact(f, 2, &out), DecodeResult::kOk);
  EXPECT_DOUBLE_EQ(out.peak_torque_nm, 32767 * 0.01);
  EXPECT_EQ(out.duration_cycles, 65535u);
  EXPECT_EQ(out.pulses, 15);
}

// The frame with byte `byte` replaced by `value` and its CRC made right again.
CanFrame resealed(CanFrame f, int byte, uint8_t value) {
  f.data[byte] = value;
  f.data[7] = e2e_crc(f.id, f.data, 7);
  return f;
}

TEST(ContactCodec, RefusesWhatIsNotAValidFrame) {
  ContactMsg in, out;
  in.klass = 1;
  CanFrame f;
  ASSERT_EQ(encode_contact(3, in, &f), EncodeResult::kOk);
  EXPECT_EQ(decode_contact(f, 4, &out), DecodeResult::kWrongNode);
  CanFrame flipped = f;
  flipped.data[2] ^= 0x01;
  EXPECT_EQ(decode_contact(flipped, 3, &out), DecodeResult::kBadCrc);
  const uint8_t b0 = f.data[0];
  EXPECT_EQ(decode_contact(resealed(f, 0, b0 | 0x80), 3, &out), DecodeResult::kBadField)
      << "a reserved bit";
  EXPECT_EQ(decode_contact(resealed(f, 0, (b0 & 0xF0) | 4), 3, &out), DecodeResult::kBadField)
      << "class 4: none such";
  in.klass = 4;
  EXPECT_EQ(encode_contact(3, in, &f), EncodeResult::kBadField);
  in.klass = 0;
  in.peak_torque_nm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_contact(3, in, &f), EncodeResult::kNotFinite);
}

}  // namespace
}  // namespace mrm
