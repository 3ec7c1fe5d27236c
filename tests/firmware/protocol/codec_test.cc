// SPDX-License-Identifier: Apache-2.0
// Codec unit tests: round trips at the range limits, saturation, NaN/inf
// rejection, every id / DLC / format check, CRC and field validation.
#include "firmware/protocol/codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <set>
#include <string>

#include "firmware/protocol/e2e.h"
#include "firmware/protocol/quantize.h"
#include "firmware/protocol/wire_format.h"
#include "tests/support/decode_result.h"

namespace mrm {
namespace {

using namespace wire;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const double kPosMax = kPositionMaxCounts * kPositionLsbRad;
const double kJtMax = kJointTorqueMaxCounts * kJointTorqueLsbNm;
const double kMtMax = kMotorTorqueMaxCounts * kMotorTorqueLsbNm;

// A frame filled with a pattern, to prove a failed encode leaves it untouched.
CanFrame poisoned() {
  CanFrame f;
  f.id = 0x5A5;
  f.len = 3;
  f.flags = 0;
  std::memset(f.data, 0xA5, sizeof(f.data));
  return f;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.flags == b.flags &&
         std::memcmp(a.data, b.data, sizeof(a.data)) == 0;
}

// Recomputes the CRC after a test tampered with the payload.
void reseal(CanFrame* f, uint8_t crc_byte) {
  f->data[crc_byte] = e2e_crc(f->id, f->data, crc_byte);
}

// ---- SENSOR --------------------------------------------------------------------

TEST(SensorCodec, RoundTripAtLimitsForEveryNode) {
  const double positions[] = {0.0, kPosMax, -kPosMax, 1.234567, -0.5, kPositionLsbRad};
  const double torques[] = {0.0, kJtMax, -kJtMax, 12.3456, -0.001};
  for (uint8_t node = kMinNode; node <= kMaxNode; ++node) {
    for (double p : positions) {
      for (double t : torques) {
        SensorMsg in;
        in.position_rad = p;
        in.joint_torque_nm = t;
        in.cycle = static_cast<uint8_t>(node * 7);
        in.alive = node % 16;
        in.encoder_fault = node & 1;
        in.torque_sensor_fault = node & 2;
        in.amp_watchdog = node & 4;
        CanFrame f;
        ASSERT_EQ(encode_sensor(node, in, &f), EncodeResult::kOk);
        EXPECT_EQ(f.id, kSensorBase + node);
        EXPECT_EQ(f.len, kSensorDlc);
        EXPECT_EQ(f.flags, 0);
        SensorMsg out;
        ASSERT_EQ(decode_sensor(f, node, &out), DecodeResult::kOk);
        EXPECT_EQ(out.position_rad, counts_to_position(position_to_counts(p)));
        EXPECT_NEAR(out.position_rad, p, kPositionLsbRad / 2);
        EXPECT_EQ(out.joint_torque_nm, counts_to_joint_torque(joint_torque_to_counts(t)));
        EXPECT_NEAR(out.joint_torque_nm, t, kJointTorqueLsbNm / 2);
        EXPECT_EQ(out.cycle, in.cycle);
        EXPECT_EQ(out.alive, in.alive);
        EXPECT_EQ(out.encoder_fault, in.encoder_fault);
        EXPECT_EQ(out.torque_sensor_fault, in.torque_sensor_fault);
        EXPECT_EQ(out.amp_watchdog, in.amp_watchdog);
      }
    }
  }
}

TEST(SensorCodec, LittleEndianLayout) {
  SensorMsg in;
  in.position_rad = 0x123456 * kPositionLsbRad;
  in.joint_torque_nm = -2 * kJointTorqueLsbNm;
  in.cycle = 0xC7;
  in.alive = 0x9;
  in.torque_sensor_fault = true;
  CanFrame f;
  ASSERT_EQ(encode_sensor(1, in, &f), EncodeResult::kOk);
  EXPECT_EQ(f.data[0], 0x56);
  EXPECT_EQ(f.data[1], 0x34);
  EXPECT_EQ(f.data[2], 0x12);
  EXPECT_EQ(f.data[3], 0xFE);
  EXPECT_EQ(f.data[4], 0xFF);
  EXPECT_EQ(f.data[5], 0xC7);
  EXPECT_EQ(f.data[6], 0x29);
  const uint8_t expect_input[] = {0x81, 0x01, 0x56, 0x34, 0x12, 0xFE, 0xFF, 0xC7, 0x29};
  EXPECT_EQ(f.data[7], crc8h2f(expect_input, sizeof(expect_input)));
}

TEST(SensorCodec, OutOfRangeSaturates) {
  struct Case {
    double p, t;
    int32_t pc, tc;
  } cases[] = {
      {100.0, 0.0, kPositionMaxCounts, 0},
      {-100.0, 0.0, kPositionMinCounts, 0},
      {0.0, 40.0, 0, kJointTorqueMaxCounts},
      {0.0, -1e300, 0, kJointTorqueMinCounts},
      {kPosMax + kPositionLsbRad, -kJtMax - kJointTorqueLsbNm, kPositionMaxCounts,
       kJointTorqueMinCounts},
  };
  for (const Case& c : cases) {
    SensorMsg in;
    in.position_rad = c.p;
    in.joint_torque_nm = c.t;
    CanFrame f;
    ASSERT_EQ(encode_sensor(3, in, &f), EncodeResult::kSaturated);
    SensorMsg out;
    ASSERT_EQ(decode_sensor(f, 3, &out), DecodeResult::kOk);  // a saturated frame is valid
    EXPECT_EQ(out.position_rad, counts_to_position(c.pc));
    EXPECT_EQ(out.joint_torque_nm, counts_to_joint_torque(c.tc));
  }
}

TEST(SensorCodec, NonFiniteRejectedAndNothingWritten) {
  for (double bad : {kNan, kInf, -kInf}) {
    for (int field = 0; field < 2; ++field) {
      SensorMsg in;
      (field == 0 ? in.position_rad : in.joint_torque_nm) = bad;
      CanFrame f = poisoned();
      EXPECT_EQ(encode_sensor(1, in, &f), EncodeResult::kNotFinite);
      EXPECT_TRUE(same(f, poisoned()));
    }
  }
}

TEST(SensorCodec, BadNodeAndAliveRejected) {
  CanFrame f = poisoned();
  EXPECT_EQ(encode_sensor(0, SensorMsg{}, &f), EncodeResult::kBadNode);
  EXPECT_EQ(encode_sensor(64, SensorMsg{}, &f), EncodeResult::kBadNode);
  SensorMsg in;
  in.alive = 16;
  EXPECT_EQ(encode_sensor(1, in, &f), EncodeResult::kBadField);
  EXPECT_TRUE(same(f, poisoned()));
}

TEST(SensorCodec, ReservedValuesRejected) {
  CanFrame f;
  ASSERT_EQ(encode_sensor(1, SensorMsg{}, &f), EncodeResult::kOk);
  SensorMsg out;
  CanFrame g = f;
  g.data[0] = 0x00, g.data[1] = 0x00, g.data[2] = 0x80;  // -2^23
  reseal(&g, kSensorCrcByte);
  EXPECT_EQ(decode_sensor(g, 1, &out), DecodeResult::kBadField);
  g = f;
  g.data[3] = 0x00, g.data[4] = 0x80;  // -32768
  reseal(&g, kSensorCrcByte);
  EXPECT_EQ(decode_sensor(g, 1, &out), DecodeResult::kBadField);
  g = f;
  g.data[6] |= kSensorFlagReserved;
  reseal(&g, kSensorCrcByte);
  EXPECT_EQ(decode_sensor(g, 1, &out), DecodeResult::kBadField);
}

// Every single-bit error in the payload or the CRC byte is caught.
TEST(SensorCodec, EverySingleBitFlipIsBadCrc) {
  SensorMsg in;
  in.position_rad = 3.3;
  in.joint_torque_nm = -7.0;
  CanFrame f;
  ASSERT_EQ(encode_sensor(5, in, &f), EncodeResult::kOk);
  for (int bit = 0; bit < kSensorDlc * 8; ++bit) {
    CanFrame g = f;
    g.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    SensorMsg out;
    EXPECT_EQ(decode_sensor(g, 5, &out), DecodeResult::kBadCrc) << "bit " << bit;
  }
}

// The data ID in the CRC: the same bytes under another node's id fail the CRC.
TEST(SensorCodec, FrameMovedToAnotherIdFailsCrc) {
  CanFrame f;
  ASSERT_EQ(encode_sensor(1, SensorMsg{}, &f), EncodeResult::kOk);
  f.id = sensor_id(2);
  SensorMsg out;
  EXPECT_EQ(decode_sensor(f, 2, &out), DecodeResult::kBadCrc);
}

// ---- COMMAND -------------------------------------------------------------------

TEST(CommandCodec, RoundTripAtLimits) {
  for (uint8_t node : {uint8_t{1}, uint8_t{6}, uint8_t{63}}) {
    for (double t : {0.0, kMtMax, -kMtMax, 0.1234, -kMotorTorqueLsbNm}) {
      for (bool enable : {false, true}) {
        CommandMsg in;
        in.motor_torque_nm = t;
        in.cycle = 255;
        in.alive = 15;
        in.torque_enable = enable;
        CanFrame f;
        ASSERT_EQ(encode_command(node, in, &f), EncodeResult::kOk);
        EXPECT_EQ(f.id, kCommandBase + node);
        EXPECT_EQ(f.len, kCommandDlc);
        CommandMsg out;
        ASSERT_EQ(decode_command(f, node, &out), DecodeResult::kOk);
        EXPECT_EQ(out.motor_torque_nm, counts_to_motor_torque(motor_torque_to_counts(t)));
        EXPECT_NEAR(out.motor_torque_nm, t, kMotorTorqueLsbNm / 2);
        EXPECT_EQ(out.cycle, 255);
        EXPECT_EQ(out.alive, 15);
        EXPECT_EQ(out.torque_enable, enable);
      }
    }
  }
}

TEST(CommandCodec, SaturatesAndRejects) {
  CommandMsg in;
  in.motor_torque_nm = 0.7;
  CanFrame f;
  ASSERT_EQ(encode_command(1, in, &f), EncodeResult::kSaturated);
  CommandMsg out;
  ASSERT_EQ(decode_command(f, 1, &out), DecodeResult::kOk);
  EXPECT_EQ(out.motor_torque_nm, kMtMax);
  in.motor_torque_nm = -5.0;
  ASSERT_EQ(encode_command(1, in, &f), EncodeResult::kSaturated);
  ASSERT_EQ(decode_command(f, 1, &out), DecodeResult::kOk);
  EXPECT_EQ(out.motor_torque_nm, -kMtMax);

  for (double bad : {kNan, kInf, -kInf}) {
    in.motor_torque_nm = bad;
    CanFrame g = poisoned();
    EXPECT_EQ(encode_command(1, in, &g), EncodeResult::kNotFinite);
    EXPECT_TRUE(same(g, poisoned()));
  }
  CommandMsg reserved;
  ASSERT_EQ(encode_command(1, reserved, &f), EncodeResult::kOk);
  f.data[kCommandAliveByte] |= 0x40;
  reseal(&f, kCommandCrcByte);
  EXPECT_EQ(decode_command(f, 1, &out), DecodeResult::kBadField);
}

// Decoders read nothing at or beyond len: garbage there changes nothing.
TEST(CommandCodec, IgnoresBytesBeyondLen) {
  CommandMsg in;
  in.motor_torque_nm = 0.25;
  in.torque_enable = true;
  CanFrame f;
  ASSERT_EQ(encode_command(2, in, &f), EncodeResult::kOk);
  for (int i = kCommandDlc; i < 64; ++i) f.data[i] = 0xFF;
  CommandMsg out;
  ASSERT_EQ(decode_command(f, 2, &out), DecodeResult::kOk);
  EXPECT_EQ(out.motor_torque_nm, counts_to_motor_torque(motor_torque_to_counts(0.25)));
}

// ---- STATUS --------------------------------------------------------------------

TEST(StatusCodec, DrivePageRoundTrip) {
  StatusMsg in;
  in.page = StatusPage::kDrive;
  in.alive = 7;
  in.drive.state = DriveState::kFault;
  in.drive.fault = FaultCode::kTorqueSensorFault;
  in.drive.active_limits = 0x07;
  in.drive.missed_cycles = 255;
  in.drive.rejected_frames = 3;
  CanFrame f;
  ASSERT_EQ(encode_status(4, in, &f), EncodeResult::kOk);
  EXPECT_EQ(f.id, kStatusBase + 4);
  EXPECT_EQ(f.len, kStatusDlc);
  EXPECT_EQ(f.data[kStatusMuxByte] >> 4, 0);
  StatusMsg out;
  ASSERT_EQ(decode_status(f, 4, &out), DecodeResult::kOk);
  EXPECT_EQ(out.page, StatusPage::kDrive);
  EXPECT_EQ(out.alive, 7);
  EXPECT_EQ(out.drive.state, DriveState::kFault);
  EXPECT_EQ(out.drive.fault, FaultCode::kTorqueSensorFault);
  EXPECT_EQ(out.drive.active_limits, 0x07);
  EXPECT_EQ(out.drive.missed_cycles, 255u);
  EXPECT_EQ(out.drive.rejected_frames, 3u);
  EXPECT_EQ(out.timing.compute_max_us, 0u);
}

TEST(StatusCodec, TimingPageRoundTripAndSaturation) {
  StatusMsg in;
  in.page = StatusPage::kTiming;
  in.alive = 15;
  in.timing = {65535, 12, 999};
  CanFrame f;
  ASSERT_EQ(encode_status(63, in, &f), EncodeResult::kOk);
  EXPECT_EQ(f.data[kStatusMuxByte], 0x1F);
  StatusMsg out;
  ASSERT_EQ(decode_status(f, 63, &out), DecodeResult::kOk);
  EXPECT_EQ(out.page, StatusPage::kTiming);
  EXPECT_EQ(out.timing.wake_latency_p99_us, 65535u);
  EXPECT_EQ(out.timing.wake_latency_max_us, 12u);
  EXPECT_EQ(out.timing.compute_max_us, 999u);

  in.timing = {70000, 1, 1u << 31};
  ASSERT_EQ(encode_status(63, in, &f), EncodeResult::kSaturated);
  ASSERT_EQ(decode_status(f, 63, &out), DecodeResult::kOk);
  EXPECT_EQ(out.timing.wake_latency_p99_us, 65535u);
  EXPECT_EQ(out.timing.compute_max_us, 65535u);

  StatusMsg d;
  d.drive.missed_cycles = 256;
  ASSERT_EQ(encode_status(1, d, &f), EncodeResult::kSaturated);
  ASSERT_EQ(decode_status(f, 1, &out), DecodeResult::kOk);
  EXPECT_EQ(out.drive.missed_cycles, 255u);
}

TEST(StatusCodec, InvalidFieldsRejected) {
  CanFrame f = poisoned();
  StatusMsg in;
  in.drive.state = static_cast<DriveState>(kDriveStateMax + 1);
  EXPECT_EQ(encode_status(1, in, &f), EncodeResult::kBadField);
  in = StatusMsg{};
  in.drive.fault = static_cast<FaultCode>(kFaultCodeMax + 1);
  EXPECT_EQ(encode_status(1, in, &f), EncodeResult::kBadField);
  in = StatusMsg{};
  in.drive.active_limits = 0x08;
  EXPECT_EQ(encode_status(1, in, &f), EncodeResult::kBadField);
  in = StatusMsg{};
  in.page = static_cast<StatusPage>(2);
  EXPECT_EQ(encode_status(1, in, &f), EncodeResult::kBadField);
  EXPECT_TRUE(same(f, poisoned()));

  ASSERT_EQ(encode_status(1, StatusMsg{}, &f), EncodeResult::kOk);
  StatusMsg out;
  struct Tamper {
    uint8_t byte, value;
  } tampers[] = {{kStatusMuxByte, 0x20},
                 {kStatusDriveStateByte, static_cast<uint8_t>(kDriveStateMax + 1)},
                 {kStatusFaultCodeByte, static_cast<uint8_t>(kFaultCodeMax + 1)},
                 {kStatusReservedByte, 1},
                 {kStatusActiveLimitsByte, 8}};
  for (const Tamper& t : tampers) {
    CanFrame g = f;
    g.data[t.byte] = t.value;
    reseal(&g, kStatusCrcByte);
    EXPECT_EQ(decode_status(g, 1, &out), DecodeResult::kBadField) << int(t.byte);
  }
}

// ---- EMCY, HEARTBEAT, NMT, SYNC --------------------------------------------------

TEST(EmcyCodec, RoundTripAndSaturation) {
  EmcyMsg in;
  in.error_code = static_cast<uint16_t>(emcy_code_for(FaultCode::kSensorTimeout));
  in.error_register = error_register_for(FaultCode::kSensorTimeout);
  in.fault = FaultCode::kSensorTimeout;
  in.cycle = 200;
  in.detail = 0xABCDEF;
  CanFrame f;
  ASSERT_EQ(encode_emcy(9, in, &f), EncodeResult::kOk);
  EXPECT_EQ(f.id, kEmcyBase + 9);
  EXPECT_EQ(f.len, kEmcyDlc);
  EXPECT_EQ(f.data[0], 0x30);
  EXPECT_EQ(f.data[1], 0x81);
  EmcyMsg out;
  ASSERT_EQ(decode_emcy(f, 9, &out), DecodeResult::kOk);
  EXPECT_EQ(out.error_code, 0x8130);
  EXPECT_EQ(out.error_register, kErrRegGeneric | kErrRegCommunication);
  EXPECT_EQ(out.fault, FaultCode::kSensorTimeout);
  EXPECT_EQ(out.cycle, 200);
  EXPECT_EQ(out.detail, 0xABCDEFu);

  in.detail = 0x1000000;
  ASSERT_EQ(encode_emcy(9, in, &f), EncodeResult::kSaturated);
  ASSERT_EQ(decode_emcy(f, 9, &out), DecodeResult::kOk);
  EXPECT_EQ(out.detail, kEmcyDetailMax);

  in.fault = static_cast<FaultCode>(200);
  EXPECT_EQ(encode_emcy(9, in, &f), EncodeResult::kBadField);
  CanFrame g = f;
  g.data[kEmcyFaultCodeByte] = kFaultCodeMax + 1;  // the first code past the table
  EXPECT_EQ(decode_emcy(g, 9, &out), DecodeResult::kBadField);
}

TEST(EmcyCodec, EveryFaultMapsToAnErrorCode) {
  EXPECT_EQ(emcy_code_for(FaultCode::kNone), EmcyCode::kNoError);
  EXPECT_EQ(error_register_for(FaultCode::kNone), 0);
  for (uint8_t v = 1; v <= kFaultCodeMax; ++v) {
    const FaultCode fc = static_cast<FaultCode>(v);
    EXPECT_NE(emcy_code_for(fc), EmcyCode::kNoError) << to_string(fc);
    EXPECT_STRNE(to_string(emcy_code_for(fc)), "unknown");
    EXPECT_TRUE(error_register_for(fc) & kErrRegGeneric);
  }
}

TEST(HeartbeatCodec, AllStates) {
  for (NmtState s :
       {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational}) {
    CanFrame f;
    ASSERT_EQ(encode_heartbeat(1, HeartbeatMsg{s}, &f), EncodeResult::kOk);
    EXPECT_EQ(f.id, kHeartbeatBase + 1);
    EXPECT_EQ(f.len, kHeartbeatDlc);
    HeartbeatMsg out;
    ASSERT_EQ(decode_heartbeat(f, 1, &out), DecodeResult::kOk);
    EXPECT_EQ(out.state, s);
  }
  CanFrame f;
  ASSERT_EQ(encode_heartbeat(1, HeartbeatMsg{}, &f), EncodeResult::kOk);
  for (int v = 0; v < 256; ++v) {
    f.data[0] = static_cast<uint8_t>(v);
    HeartbeatMsg out;
    const bool valid = v == 0 || v == 4 || v == 5 || v == 127;
    EXPECT_EQ(decode_heartbeat(f, 1, &out), valid ? DecodeResult::kOk : DecodeResult::kBadField);
  }
  EXPECT_EQ(encode_heartbeat(1, HeartbeatMsg{static_cast<NmtState>(1)}, &f),
            EncodeResult::kBadField);
}

TEST(NmtCodec, AllCommandsAndNodes) {
  for (NmtCommand c : {NmtCommand::kStart, NmtCommand::kStop, NmtCommand::kEnterPreOperational,
                       NmtCommand::kResetNode, NmtCommand::kResetCommunication}) {
    for (uint8_t node : {uint8_t{0}, uint8_t{1}, uint8_t{63}}) {
      CanFrame f;
      ASSERT_EQ(encode_nmt(NmtMsg{c, node}, &f), EncodeResult::kOk);
      EXPECT_EQ(f.id, kNmtId);
      EXPECT_EQ(f.len, kNmtDlc);
      NmtMsg out;
      ASSERT_EQ(decode_nmt(f, &out), DecodeResult::kOk);
      EXPECT_EQ(out.command, c);
      EXPECT_EQ(out.node, node);
    }
  }
  CanFrame f;
  EXPECT_EQ(encode_nmt(NmtMsg{NmtCommand::kStart, 64}, &f), EncodeResult::kBadField);
  EXPECT_EQ(encode_nmt(NmtMsg{static_cast<NmtCommand>(3), 1}, &f), EncodeResult::kBadField);
  ASSERT_EQ(encode_nmt(NmtMsg{NmtCommand::kStart, 0}, &f), EncodeResult::kOk);
  NmtMsg out;
  f.data[0] = 3;
  EXPECT_EQ(decode_nmt(f, &out), DecodeResult::kBadField);
  f.data[0] = 1;
  f.data[1] = 64;
  EXPECT_EQ(decode_nmt(f, &out), DecodeResult::kBadField);

  EXPECT_TRUE(nmt_addresses(NmtMsg{NmtCommand::kStart, 0}, 5));
  EXPECT_TRUE(nmt_addresses(NmtMsg{NmtCommand::kStart, 5}, 5));
  EXPECT_FALSE(nmt_addresses(NmtMsg{NmtCommand::kStart, 4}, 5));
}

TEST(SyncCodec, CounterIsU32LittleEndian) {
  static_assert(kSyncDlc == 4 && kSyncCounterByte == 0 && kSyncCounterBytes == 4);
  const struct {
    uint32_t counter;
    uint8_t bytes[4];
  } cases[] = {
      {0u, {0x00, 0x00, 0x00, 0x00}},          {1u, {0x01, 0x00, 0x00, 0x00}},
      {255u, {0xFF, 0x00, 0x00, 0x00}},        {256u, {0x00, 0x01, 0x00, 0x00}},
      {65535u, {0xFF, 0xFF, 0x00, 0x00}},      {65536u, {0x00, 0x00, 0x01, 0x00}},
      {0x01000000u, {0x00, 0x00, 0x00, 0x01}}, {0x12345678u, {0x78, 0x56, 0x34, 0x12}},
      {0x80000000u, {0x00, 0x00, 0x00, 0x80}}, {0xFFFFFFFFu, {0xFF, 0xFF, 0xFF, 0xFF}},
  };
  for (const auto& c : cases) {
    CanFrame f;
    ASSERT_EQ(encode_sync(SyncMsg{c.counter}, &f), EncodeResult::kOk) << c.counter;
    EXPECT_EQ(f.id, kSyncId);
    EXPECT_EQ(f.len, kSyncDlc);
    EXPECT_EQ(f.flags, 0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(f.data[kSyncCounterByte + i], c.bytes[i]) << c.counter << " byte " << i;
    }
    SyncMsg out;
    out.counter = 0xA5A5A5A5u;  // overwritten on success
    ASSERT_EQ(decode_sync(f, &out), DecodeResult::kOk) << c.counter;
    EXPECT_EQ(out.counter, c.counter);
  }
}

TEST(SyncCodec, RoundTripsAcrossEveryByteCarryAndTheWrap) {
  // Every value of each byte, with the neighbouring bytes set, and the counter
  // running through each carry (0xFF -> 0x100, 0xFFFF -> 0x10000, ...) and the
  // 2^32 wrap, as a SYNC producer increments it.
  for (uint32_t shift = 0; shift < 32; shift += 8) {
    for (uint32_t b = 0; b < 256; ++b) {
      const uint32_t c = (b << shift) | (shift ? 0x5Au : 0u);
      CanFrame f;
      ASSERT_EQ(encode_sync(SyncMsg{c}, &f), EncodeResult::kOk);
      SyncMsg out;
      ASSERT_EQ(decode_sync(f, &out), DecodeResult::kOk);
      ASSERT_EQ(out.counter, c);
    }
  }
  for (uint32_t start : {0xF0u, 0xFFF0u, 0xFFFFF0u, 0xFFFFFFF0u}) {
    uint32_t c = start;
    for (int i = 0; i < 32; ++i, ++c) {  // unsigned: wraps 0xFFFFFFFF -> 0
      CanFrame f;
      ASSERT_EQ(encode_sync(SyncMsg{c}, &f), EncodeResult::kOk);
      SyncMsg out;
      ASSERT_EQ(decode_sync(f, &out), DecodeResult::kOk);
      ASSERT_EQ(out.counter, c);
    }
  }
}

TEST(SyncCodec, WrongLengthsAreRejectedAndLeaveOutUntouched) {
  CanFrame valid;
  ASSERT_EQ(encode_sync(SyncMsg{0x01020304u}, &valid), EncodeResult::kOk);
  for (int len = 0; len <= 64; ++len) {
    if (len == kSyncDlc) continue;
    CanFrame f = valid;
    f.len = static_cast<uint8_t>(len);
    SyncMsg out{0xDEADBEEFu};
    EXPECT_EQ(decode_sync(f, &out), DecodeResult::kWrongLength) << len;
    EXPECT_EQ(out.counter, 0xDEADBEEFu) << len;
  }
  // The old 1-byte SYNC in particular.
  CanFrame old = valid;
  old.len = 1;
  SyncMsg out;
  EXPECT_EQ(decode_sync(old, &out), DecodeResult::kWrongLength);
}

TEST(SyncCodec, CycleByteIsTheCounterLowByte) {
  static_assert(cycle_byte(0u) == 0 && cycle_byte(255u) == 255 && cycle_byte(256u) == 0);
  static_assert(cycle_byte(0x12345678u) == 0x78 && cycle_byte(0xFFFFFFFFu) == 0xFF);
  for (uint32_t c : {0u, 1u, 255u, 256u, 65535u, 0x12345678u, 0xFFFFFFFFu}) {
    CanFrame sync;
    ASSERT_EQ(encode_sync(SyncMsg{c}, &sync), EncodeResult::kOk);
    // The cycle byte a joint answers with is byte 0 of the SYNC it saw.
    EXPECT_EQ(cycle_byte(c), sync.data[kSyncCounterByte]);
    SensorMsg s;
    s.cycle = cycle_byte(c);
    CanFrame f;
    ASSERT_EQ(encode_sensor(1, s, &f), EncodeResult::kOk);
    EXPECT_EQ(f.data[kSensorCycleByte], c & kCycleByteMask);
    CommandMsg m;
    m.cycle = cycle_byte(c);
    ASSERT_EQ(encode_command(1, m, &f), EncodeResult::kOk);
    EXPECT_EQ(f.data[kCommandCycleByte], c & kCycleByteMask);
    EmcyMsg e;
    e.cycle = cycle_byte(c);
    ASSERT_TRUE(written(encode_emcy(1, e, &f)));
    EXPECT_EQ(f.data[kEmcyCycleByte], c & kCycleByteMask);
  }
}

// ---- id, node, DLC and format checks, for every decoder ---------------------------

struct DecoderCase {
  const char* name;
  uint32_t base;  // per-node COB-ID base, or the fixed id
  bool per_node;
  uint8_t dlc;
  std::function<CanFrame()> make;  // a valid frame for node 1
  std::function<DecodeResult(const CanFrame&, uint8_t)> decode;
};

std::vector<DecoderCase> decoder_cases() {
  auto enc = [](auto fn) {
    return [fn] {
      CanFrame f;
      EXPECT_TRUE(written(fn(&f)));
      return f;
    };
  };
  return {
      {"nmt", kNmtId, false, kNmtDlc, enc([](CanFrame* f) { return encode_nmt(NmtMsg{}, f); }),
       [](const CanFrame& f, uint8_t) {
         NmtMsg m;
         return decode_nmt(f, &m);
       }},
      {"sync", kSyncId, false, kSyncDlc, enc([](CanFrame* f) { return encode_sync(SyncMsg{}, f); }),
       [](const CanFrame& f, uint8_t) {
         SyncMsg m;
         return decode_sync(f, &m);
       }},
      {"sensor", kSensorBase, true, kSensorDlc,
       enc([](CanFrame* f) { return encode_sensor(1, SensorMsg{}, f); }),
       test::decode_result_classic<SensorMsg, decode_sensor>},
      {"command", kCommandBase, true, kCommandDlc,
       enc([](CanFrame* f) { return encode_command(1, CommandMsg{}, f); }),
       test::decode_result_classic<CommandMsg, decode_command>},
      {"status", kStatusBase, true, kStatusDlc,
       enc([](CanFrame* f) { return encode_status(1, StatusMsg{}, f); }),
       test::decode_result_classic<StatusMsg, decode_status>},
      {"emcy", kEmcyBase, true, kEmcyDlc,
       enc([](CanFrame* f) { return encode_emcy(1, EmcyMsg{}, f); }),
       test::decode_result_classic<EmcyMsg, decode_emcy>},
      {"heartbeat", kHeartbeatBase, true, kHeartbeatDlc,
       enc([](CanFrame* f) { return encode_heartbeat(1, HeartbeatMsg{}, f); }),
       test::decode_result_classic<HeartbeatMsg, decode_heartbeat>},
  };
}

TEST(DecodeChecks, EveryIdIsCheckedAgainstTypeAndNode) {
  for (const DecoderCase& c : decoder_cases()) {
    const CanFrame valid = c.make();
    ASSERT_EQ(c.decode(valid, 1), DecodeResult::kOk) << c.name;
    for (uint32_t id = 0; id <= kMaxStandardId; ++id) {
      CanFrame f = valid;
      f.id = id;
      const DecodeResult r = c.decode(f, 1);
      if (!c.per_node) {
        if (id != c.base) {
          EXPECT_EQ(r, DecodeResult::kWrongId) << c.name << " id " << id;
        }
      } else if (id == c.base + 1) {
        EXPECT_EQ(r, DecodeResult::kOk) << c.name;
      } else if (id > c.base && id <= c.base + kMaxNode) {
        EXPECT_EQ(r, DecodeResult::kWrongNode) << c.name << " id " << id;
      } else {
        EXPECT_EQ(r, DecodeResult::kWrongId) << c.name << " id " << id;
      }
    }
    if (c.per_node) {
      EXPECT_EQ(c.decode(valid, 0), DecodeResult::kWrongNode) << c.name;
      EXPECT_EQ(c.decode(valid, 64), DecodeResult::kWrongNode) << c.name;
    }
  }
}

TEST(DecodeChecks, EveryWrongDlcIsRejected) {
  for (const DecoderCase& c : decoder_cases()) {
    for (int len = 0; len <= 64; ++len) {
      CanFrame f = c.make();
      f.len = static_cast<uint8_t>(len);
      if (len != c.dlc) {
        EXPECT_EQ(c.decode(f, 1), DecodeResult::kWrongLength) << c.name << len;
      }
    }
  }
}

TEST(DecodeChecks, NonClassicFramesAreRejected) {
  for (const DecoderCase& c : decoder_cases()) {
    for (uint8_t flag : {CanFrame::kFlagExtended, CanFrame::kFlagFd, CanFrame::kFlagRemote,
                         CanFrame::kFlagError}) {
      CanFrame f = c.make();
      f.flags = flag;
      EXPECT_EQ(c.decode(f, 1), DecodeResult::kWrongFormat) << c.name << int(flag);
    }
  }
}

TEST(Classify, EveryId) {
  EXPECT_EQ(classify(0x000).type, MessageType::kNmt);
  EXPECT_EQ(classify(0x080).type, MessageType::kSync);
  EXPECT_EQ(classify(0x080).node, 0);
  const struct {
    uint32_t base;
    MessageType t;
  } bases[] = {{kEmcyBase, MessageType::kEmcy},
               {kSensorBase, MessageType::kSensor},
               {kCommandBase, MessageType::kCommand},
               {kStatusBase, MessageType::kStatus},
               {kHeartbeatBase, MessageType::kHeartbeat}};
  for (const auto& b : bases) {
    for (uint8_t n = 1; n <= kMaxNode; ++n) {
      const FrameKind k = classify(b.base + n);
      EXPECT_EQ(k.type, b.t);
      EXPECT_EQ(k.node, n);
    }
    EXPECT_EQ(classify(b.base + kMaxNode + 1).type, MessageType::kUnknown);
  }
  EXPECT_EQ(classify(0x001).type, MessageType::kUnknown);
  EXPECT_EQ(classify(0x600).type, MessageType::kUnknown);
}

TEST(Names, EveryResultHasADistinctName) {
  std::set<std::string> enc, dec;
  for (int v = 0; v <= static_cast<int>(EncodeResult::kBadField); ++v) {
    enc.insert(to_string(static_cast<EncodeResult>(v)));
  }
  for (int v = 0; v <= static_cast<int>(DecodeResult::kBadField); ++v) {
    dec.insert(to_string(static_cast<DecodeResult>(v)));
  }
  EXPECT_EQ(enc.size(), 5u);
  EXPECT_EQ(dec.size(), 7u);
  EXPECT_EQ(enc.count("unknown"), 0u);
  EXPECT_EQ(dec.count("unknown"), 0u);
  std::set<std::string> faults;
  for (int v = 0; v <= kFaultCodeMax; ++v) faults.insert(to_string(static_cast<FaultCode>(v)));
  EXPECT_EQ(faults.size(), kFaultCodeMax + 1u);
  EXPECT_STREQ(to_string(static_cast<FaultCode>(99)), "unknown");
  EXPECT_STREQ(to_string(DriveState::kOperationEnabled), "operation_enabled");
  EXPECT_STREQ(to_string(NmtState::kPreOperational), "pre_operational");
  EXPECT_STREQ(to_string(NmtCommand::kResetNode), "reset_node");
  EXPECT_STREQ(to_string(ActiveLimit::kVelocity), "velocity_limit");
  EXPECT_STREQ(to_string(MessageType::kSensor), "sensor");
}

}  // namespace
}  // namespace mrm
