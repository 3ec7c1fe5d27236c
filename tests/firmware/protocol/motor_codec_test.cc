// SPDX-License-Identifier: Apache-2.0
// The MOTOR frame (a module's motor encoder): round trip at its 1e-6 rad
// resolution, its id and length, the reserved bits, the CRC.
#include <gtest/gtest.h>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"

namespace mrm {
namespace {

TEST(MotorCodec, RoundTripQuantizedToTheFrame) {
  for (uint8_t node : {1, 7, 63}) {
    MotorMsg in;
    in.theta_rad = -1.23456789;
    in.cycle = 200;
    in.alive = 15;
    CanFrame f;
    ASSERT_EQ(encode_motor(node, in, &f), EncodeResult::kOk);
    EXPECT_EQ(f.id, 0x380u + node);
    EXPECT_EQ(f.len, 6);
    EXPECT_EQ(classify(f.id).type, MessageType::kMotor);
    EXPECT_EQ(classify(f.id).node, node);
    MotorMsg out;
    ASSERT_EQ(decode_motor(f, node, &out), DecodeResult::kOk);
    EXPECT_DOUBLE_EQ(out.theta_rad, -1234568 * 1e-6);  // round half away from zero
    EXPECT_EQ(out.cycle, 200);
    EXPECT_EQ(out.alive, 15);
  }
}

TEST(MotorCodec, RefusesWhatIsNotAValidFrame) {
  CanFrame f;
  MotorMsg out, in{0.5, 0, 0};
  ASSERT_EQ(encode_motor(3, in, &f), EncodeResult::kOk);
  EXPECT_NE(decode_motor(f, 4, &out), DecodeResult::kOk);  // another node's
  CanFrame bad = f;
  bad.data[1] ^= 0x01;
  EXPECT_EQ(decode_motor(bad, 3, &out), DecodeResult::kBadCrc);
  bad = f;
  bad.data[4] |= 0x80;  // reserved bit, resealed
  bad.data[5] = e2e_crc(bad.id, bad.data, 5);
  EXPECT_EQ(decode_motor(bad, 3, &out), DecodeResult::kBadField);
  bad = f;
  bad.len = 8;
  EXPECT_NE(decode_motor(bad, 3, &out), DecodeResult::kOk);
  in.alive = 16;
  EXPECT_EQ(encode_motor(3, in, &f), EncodeResult::kBadField);
}

}  // namespace
}  // namespace mrm
