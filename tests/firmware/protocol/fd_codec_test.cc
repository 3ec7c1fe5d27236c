// SPDX-License-Identifier: Apache-2.0
// The CAN FD format of the wire (BusFormat::kFd): every encoder writes the
// classic bytes in an FD frame with BRS of the table's fd_dlc; every decoder
// takes exactly that format on an FD bus and refuses the other one; and
// config/mrm_fd.dbc (generated) says the same as config/mrm.dbc but for the
// frame format.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "dbc/dbc.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "tests/support/decode_result.h"

namespace mrm {
namespace {

using namespace wire;

constexpr uint8_t kFd = CanFrame::kFlagFd | CanFrame::kFlagBrs;

// One message type: a valid frame of node 3 in a format, and its decoder.
struct Kind {
  const char* name;
  uint8_t classic_dlc, fd_dlc;
  std::function<EncodeResult(BusFormat, CanFrame*)> encode;
  std::function<DecodeResult(const CanFrame&, BusFormat)> decode;
};

std::vector<Kind> kinds() {
  SensorMsg s;
  s.position_rad = -1.2345;
  s.joint_torque_nm = 3.21;
  s.cycle = 0xA7;
  s.alive = 9;
  s.torque_sensor_fault = true;
  CommandMsg c;
  c.motor_torque_nm = -0.123;
  c.cycle = 0x5C;
  c.alive = 14;
  c.torque_enable = true;
  StatusMsg st;
  st.page = StatusPage::kTiming;
  st.alive = 3;
  st.timing.compute_max_us = 77;
  EmcyMsg e;
  e.error_code = 0x8130;
  e.fault = FaultCode::kSensorTimeout;
  e.detail = 12345;
  return {
      {"nmt", kNmtDlc, kNmtFdDlc,
       [](BusFormat f, CanFrame* o) {
         return encode_nmt({NmtCommand::kResetNode, 3}, o, f);
       },
       [](const CanFrame& x, BusFormat f) {
         NmtMsg m;
         return decode_nmt(x, &m, f);
       }},
      {"sync", kSyncDlc, kSyncFdDlc,
       [](BusFormat f, CanFrame* o) { return encode_sync({0xDEADBEEF}, o, f); },
       [](const CanFrame& x, BusFormat f) {
         SyncMsg m;
         return decode_sync(x, &m, f);
       }},
      {"sensor", kSensorDlc, kSensorFdDlc,
       [s](BusFormat f, CanFrame* o) { return encode_sensor(3, s, o, f); },
       [](const CanFrame& x, BusFormat f) {
         return test::decode_result<SensorMsg, decode_sensor>(x, 3, f);
       }},
      {"command", kCommandDlc, kCommandFdDlc,
       [c](BusFormat f, CanFrame* o) { return encode_command(3, c, o, f); },
       [](const CanFrame& x, BusFormat f) {
         return test::decode_result<CommandMsg, decode_command>(x, 3, f);
       }},
      {"status", kStatusDlc, kStatusFdDlc,
       [st](BusFormat f, CanFrame* o) { return encode_status(3, st, o, f); },
       [](const CanFrame& x, BusFormat f) {
         return test::decode_result<StatusMsg, decode_status>(x, 3, f);
       }},
      {"emcy", kEmcyDlc, kEmcyFdDlc,
       [e](BusFormat f, CanFrame* o) { return encode_emcy(3, e, o, f); },
       [](const CanFrame& x, BusFormat f) {
         return test::decode_result<EmcyMsg, decode_emcy>(x, 3, f);
       }},
      {"heartbeat", kHeartbeatDlc, kHeartbeatFdDlc,
       [](BusFormat f, CanFrame* o) { return encode_heartbeat(3, {NmtState::kOperational}, o, f); },
       [](const CanFrame& x, BusFormat f) {
         return test::decode_result<HeartbeatMsg, decode_heartbeat>(x, 3, f);
       }},
  };
}

CanFrame make(const Kind& k, BusFormat f) {
  CanFrame out;
  EXPECT_TRUE(written(k.encode(f, &out))) << k.name;
  return out;
}

TEST(FdFrames, CarryTheClassicBytesWithFdfAndBrsAtTheTablesLength) {
  for (const Kind& k : kinds()) {
    const CanFrame c = make(k, BusFormat::kClassic);
    const CanFrame f = make(k, BusFormat::kFd);
    EXPECT_EQ(c.flags, 0) << k.name;
    EXPECT_EQ(f.flags, kFd) << k.name;
    EXPECT_EQ(c.len, k.classic_dlc) << k.name;
    EXPECT_EQ(f.len, k.fd_dlc) << k.name;
    EXPECT_EQ(f.id, c.id) << k.name;
    EXPECT_EQ(std::memcmp(f.data, c.data, c.len), 0) << k.name;
    EXPECT_EQ(format_of(f), BusFormat::kFd) << k.name;
    EXPECT_EQ(format_of(c), BusFormat::kClassic) << k.name;
    EXPECT_EQ(k.decode(f, BusFormat::kFd), DecodeResult::kOk) << k.name;
    EXPECT_EQ(k.decode(c, BusFormat::kClassic), DecodeResult::kOk) << k.name;
  }
}

TEST(FdFrames, EachBusRefusesTheOtherFormatAndFdWithoutBrs) {
  for (const Kind& k : kinds()) {
    const CanFrame c = make(k, BusFormat::kClassic);
    CanFrame f = make(k, BusFormat::kFd);
    EXPECT_EQ(k.decode(c, BusFormat::kFd), DecodeResult::kWrongFormat) << k.name;
    EXPECT_EQ(k.decode(f, BusFormat::kClassic), DecodeResult::kWrongFormat) << k.name;
    for (uint8_t flags :
         {uint8_t{CanFrame::kFlagFd},              // no BRS
          uint8_t{CanFrame::kFlagBrs},             // BRS alone
          uint8_t{kFd | CanFrame::kFlagExtended},  // 29-bit id
          uint8_t{kFd | CanFrame::kFlagRemote}, uint8_t{kFd | CanFrame::kFlagError}}) {
      f.flags = flags;
      EXPECT_EQ(k.decode(f, BusFormat::kFd), DecodeResult::kWrongFormat)
          << k.name << " flags " << int(flags);
    }
  }
}

TEST(FdFrames, EveryOtherLengthIsRefused) {
  for (const Kind& k : kinds()) {
    for (int len = 0; len <= 64; ++len) {
      CanFrame f = make(k, BusFormat::kFd);
      f.len = static_cast<uint8_t>(len);
      const DecodeResult r = k.decode(f, BusFormat::kFd);
      if (len == k.fd_dlc) {
        EXPECT_EQ(r, DecodeResult::kOk) << k.name;
      } else {
        EXPECT_EQ(r, DecodeResult::kWrongLength) << k.name << " len " << len;
      }
    }
  }
}

TEST(FdFrames, TheE2eChecksStayTheSame) {
  CanFrame f = make(kinds()[2], BusFormat::kFd);  // sensor
  SensorMsg m;
  for (int bit = 0; bit < 8 * kSensorCrcByte; ++bit) {
    CanFrame x = f;
    x.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_EQ(decode_sensor(x, 3, &m, BusFormat::kFd), DecodeResult::kBadCrc) << bit;
  }
  CanFrame moved = f;
  moved.id = sensor_id(4);
  EXPECT_EQ(decode_sensor(moved, 4, &m, BusFormat::kFd), DecodeResult::kBadCrc);
  ASSERT_EQ(decode_sensor(f, 3, &m, BusFormat::kFd), DecodeResult::kOk);
  EXPECT_EQ(m.cycle, 0xA7);
  EXPECT_EQ(m.alive, 9);
  EXPECT_TRUE(m.torque_sensor_fault);
}

// config/mrm_fd.dbc: the classic DBC's messages and signals, each marked
// StandardCAN_FD (VFrameFormat 14) with BRS, of length fd_dlc.
TEST(FdDbc, IsTheClassicDbcInFdFrames) {
  const dbc::ParseResult c = dbc::parse_file(MRM_SOURCE_DIR "/config/mrm.dbc");
  const dbc::ParseResult f = dbc::parse_file(MRM_SOURCE_DIR "/config/mrm_fd.dbc");
  ASSERT_TRUE(c.ok()) << c.error->line << ": " << c.error->message;
  ASSERT_TRUE(f.ok()) << f.error->line << ": " << f.error->message;
  ASSERT_EQ(f.db.messages.size(), c.db.messages.size());
  for (const dbc::Message& cm : c.db.messages) {
    const dbc::Message* fm = f.db.message(cm.id);
    ASSERT_NE(fm, nullptr) << cm.name;
    EXPECT_EQ(fm->name, cm.name);
    const FrameKind k = classify(cm.id);
    const char* table_name = k.type == MessageType::kNmt         ? "NMT"
                             : k.type == MessageType::kSync      ? "SYNC"
                             : k.type == MessageType::kSensor    ? "SENSOR"
                             : k.type == MessageType::kCommand   ? "COMMAND"
                             : k.type == MessageType::kStatus    ? "STATUS"
                             : k.type == MessageType::kEmcy      ? "EMCY"
                             : k.type == MessageType::kHeartbeat ? "HEARTBEAT"
                             : k.type == MessageType::kMotor     ? "MOTOR"
                             : k.type == MessageType::kContact   ? "CONTACT"
                                                                 : "";
    bool found = false;
    for (const wire::Message& w : kMessages) {
      if (std::string(w.name) != table_name) continue;
      found = true;
      EXPECT_EQ(cm.dlc, w.dlc) << cm.name;
      EXPECT_EQ(fm->dlc, w.fd_dlc) << cm.name;
    }
    EXPECT_TRUE(found) << cm.name;
    EXPECT_EQ(fm->attributes.count("VFrameFormat") ? fm->attributes.at("VFrameFormat") : "", "14")
        << cm.name;
    EXPECT_EQ(fm->attributes.count("CANFD_BRS") ? fm->attributes.at("CANFD_BRS") : "", "1")
        << cm.name;
    EXPECT_EQ(cm.attributes.count("VFrameFormat"), 0u) << cm.name;
    EXPECT_EQ(fm->cycle_time_ms(), cm.cycle_time_ms()) << cm.name;
    ASSERT_EQ(fm->signals.size(), cm.signals.size()) << cm.name;
    for (size_t i = 0; i < cm.signals.size(); ++i) {
      const dbc::Signal& a = cm.signals[i];
      const dbc::Signal& b = fm->signals[i];
      EXPECT_EQ(b.name, a.name);
      EXPECT_EQ(b.start_bit, a.start_bit) << cm.name << "." << a.name;
      EXPECT_EQ(b.length, a.length) << cm.name << "." << a.name;
      EXPECT_EQ(b.is_signed, a.is_signed) << cm.name << "." << a.name;
      EXPECT_EQ(b.factor, a.factor) << cm.name << "." << a.name;
      EXPECT_EQ(b.minimum, a.minimum) << cm.name << "." << a.name;
      EXPECT_EQ(b.maximum, a.maximum) << cm.name << "." << a.name;
      EXPECT_EQ(b.value_table, a.value_table) << cm.name << "." << a.name;
    }
  }
}

}  // namespace
}  // namespace mrm
