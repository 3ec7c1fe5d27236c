// SPDX-License-Identifier: Apache-2.0
// config/mrm.dbc and the codec must describe the same wire: frames encoded by
// the codec are decoded through the DBC and compared signal by signal, and the
// DBC's ids, DLCs, bit positions, factors, ranges, cycle times and value tables
// are checked against wire_format.h and the enums' names.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

#include "dbc/dbc.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/quantize.h"
#include "firmware/protocol/wire_format.h"

namespace mrm {
namespace {

using namespace wire;
using dbc::Database;
using dbc::Message;
using dbc::Signal;

constexpr int kDbcNodes = 6;

const Database& db() {
  static const Database d = [] {
    dbc::ParseResult r = dbc::parse_file(MRM_SOURCE_DIR "/config/mrm.dbc");
    if (!r.ok()) {
      ADD_FAILURE() << "config/mrm.dbc:" << r.error->line << ": " << r.error->message;
    }
    return r.db;
  }();
  return d;
}

const Message& msg(const std::string& name) {
  static const Message kEmpty;
  const Message* m = db().message(name);
  EXPECT_NE(m, nullptr) << name;
  return m ? *m : kEmpty;
}

std::string jname(const char* prefix, int node) {
  return std::string(prefix) + "_J" + std::to_string(node);
}

// Expected signal values: the physical value and its tolerance (half an LSB).
struct Expect {
  double value;
  double tol;
};
using Expected = std::map<std::string, Expect>;

Expect exact(double v) { return {v, 0.0}; }

// Decodes f through the DBC message and checks that exactly the expected
// signals are present, each equal to its expected value.
void agree(const Message& m, const CanFrame& f, const Expected& want) {
  ASSERT_EQ(m.id, f.id) << m.name;
  ASSERT_EQ(m.dlc, f.len) << m.name;
  const auto got = dbc::decode(m, f.data, f.len);
  std::map<std::string, double> by_name;
  for (const auto& v : got) by_name[v.signal->name] = v.physical;
  for (const auto& [name, e] : want) {
    auto it = by_name.find(name);
    if (it == by_name.end()) {
      ADD_FAILURE() << m.name << ": DBC has no signal " << name;
      continue;
    }
    EXPECT_NEAR(it->second, e.value, e.tol) << m.name << "." << name;
  }
  for (const auto& [name, v] : by_name) {
    EXPECT_TRUE(want.count(name)) << m.name << ": DBC signal " << name << " = " << v
                                  << " not checked against the codec";
  }
}

// Checks one signal's layout against the wire constants.
void layout(const Message& m, const char* name, uint32_t start_bit, uint32_t length, bool is_signed,
            double factor = 1.0) {
  const Signal* s = m.signal(name);
  ASSERT_NE(s, nullptr) << m.name << "." << name;
  EXPECT_EQ(s->start_bit, start_bit) << m.name << "." << name;
  EXPECT_EQ(s->length, length) << m.name << "." << name;
  EXPECT_EQ(s->is_signed, is_signed) << m.name << "." << name;
  EXPECT_EQ(s->byte_order, dbc::ByteOrder::kLittleEndian) << m.name << "." << name;
  EXPECT_EQ(s->factor, factor) << m.name << "." << name;
  EXPECT_EQ(s->offset, 0.0) << m.name << "." << name;
}

void range(const Message& m, const char* name, double max_physical, double lsb) {
  const Signal* s = m.signal(name);
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->maximum, max_physical, lsb * 1e-3) << m.name << "." << name;
  EXPECT_NEAR(s->minimum, -max_physical, lsb * 1e-3) << m.name << "." << name;
}

TEST(DbcAgreement, ParsesAndListsEveryMessage) {
  const dbc::ParseResult r = dbc::parse_file(MRM_SOURCE_DIR "/config/mrm.dbc");
  ASSERT_TRUE(r.ok()) << r.error->line << ": " << r.error->message;
  EXPECT_EQ(r.db.messages.size(), 2u + 7u * kDbcNodes);
}

TEST(DbcAgreement, IdsDlcsAndCycleTimes) {
  EXPECT_EQ(msg("NMT").id, kNmtId);
  EXPECT_EQ(msg("NMT").dlc, kNmtDlc);
  EXPECT_EQ(msg("NMT").cycle_time_ms(), 0u);
  EXPECT_EQ(msg("SYNC").id, kSyncId);
  EXPECT_EQ(msg("SYNC").dlc, kSyncDlc);
  EXPECT_EQ(msg("SYNC").cycle_time_ms(), kControlCycleMs);
  for (int n = 1; n <= kDbcNodes; ++n) {
    const uint8_t node = static_cast<uint8_t>(n);
    struct {
      const char* prefix;
      uint32_t id;
      uint8_t dlc;
      uint32_t cycle_ms;
    } rows[] = {
        {"SENSOR", sensor_id(node), kSensorDlc, kControlCycleMs},
        {"COMMAND", command_id(node), kCommandDlc, kControlCycleMs},
        {"STATUS", status_id(node), kStatusDlc, kStatusCycleMs},
        {"EMCY", emcy_id(node), kEmcyDlc, 0},
        {"HEARTBEAT", heartbeat_id(node), kHeartbeatDlc, kHeartbeatCycleMs},
        {"MOTOR", 0x380u + node, 6, kControlCycleMs},
    };
    for (const auto& row : rows) {
      const Message& m = msg(jname(row.prefix, n));
      EXPECT_EQ(m.id, row.id) << m.name;
      EXPECT_FALSE(m.extended) << m.name;
      EXPECT_EQ(m.dlc, row.dlc) << m.name;
      EXPECT_EQ(m.cycle_time_ms(), row.cycle_ms) << m.name;
      EXPECT_EQ(classify(m.id).node, node) << m.name;
    }
  }
}

TEST(DbcAgreement, BitLayoutsFactorsAndRanges) {
  layout(msg("NMT"), "Command", kNmtCommandByte * 8, 8, false);
  layout(msg("NMT"), "Node", kNmtNodeByte * 8, 8, false);
  layout(msg("SYNC"), "Counter", kSyncCounterByte * 8, kSyncCounterBytes * 8, false);
  EXPECT_EQ(msg("SYNC").signal("Counter")->minimum, 0.0);
  EXPECT_EQ(msg("SYNC").signal("Counter")->maximum, static_cast<double>(kSyncCounterMax));
  for (int n = 1; n <= kDbcNodes; ++n) {
    const Message& s = msg(jname("SENSOR", n));
    layout(s, "Position", kSensorPositionByte * 8, kSensorPositionBits, true, kPositionLsbRad);
    range(s, "Position", kPositionMaxCounts * kPositionLsbRad, kPositionLsbRad);
    layout(s, "JointTorque", kSensorTorqueByte * 8, 16, true, kJointTorqueLsbNm);
    range(s, "JointTorque", kJointTorqueMaxCounts * kJointTorqueLsbNm, kJointTorqueLsbNm);
    EXPECT_EQ(s.signal("Position")->unit, "rad");
    EXPECT_EQ(s.signal("JointTorque")->unit, "Nm");
    layout(s, "Cycle", kSensorCycleByte * 8, 8, false);
    layout(s, "AliveCounter", kSensorAliveByte * 8, 4, false);
    layout(s, "EncoderFault", kSensorAliveByte * 8 + 4, 1, false);
    layout(s, "TorqueSensorFault", kSensorAliveByte * 8 + 5, 1, false);
    layout(s, "AmpWatchdog", kSensorAliveByte * 8 + 6, 1, false);
    layout(s, "Crc", kSensorCrcByte * 8, 8, false);

    // MOTOR, written out by hand (the motor encoder: 1e-6 rad, int24).
    const Message& mo = msg(jname("MOTOR", n));
    layout(mo, "MotorPosition", 0, 24, true, 1e-6);
    range(mo, "MotorPosition", 8388607 * 1e-6, 1e-6);
    EXPECT_EQ(mo.signal("MotorPosition")->unit, "rad");
    layout(mo, "Cycle", 24, 8, false);
    layout(mo, "AliveCounter", 32, 4, false);
    layout(mo, "Crc", 40, 8, false);

    const Message& c = msg(jname("COMMAND", n));
    layout(c, "MotorTorque", kCommandTorqueByte * 8, 16, true, kMotorTorqueLsbNm);
    range(c, "MotorTorque", kMotorTorqueMaxCounts * kMotorTorqueLsbNm, kMotorTorqueLsbNm);
    layout(c, "Cycle", kCommandCycleByte * 8, 8, false);
    layout(c, "AliveCounter", kCommandAliveByte * 8, 4, false);
    layout(c, "TorqueEnable", kCommandAliveByte * 8 + 4, 1, false);
    layout(c, "Crc", kCommandCrcByte * 8, 8, false);

    const Message& t = msg(jname("STATUS", n));
    layout(t, "Page", kStatusMuxByte * 8 + kStatusMuxShift, 4, false);
    EXPECT_TRUE(t.signal("Page")->is_multiplexer);
    EXPECT_EQ(t.multiplexer(), t.signal("Page"));
    layout(t, "AliveCounter", kStatusMuxByte * 8, 4, false);
    layout(t, "Crc", kStatusCrcByte * 8, 8, false);
    const struct {
      const char* name;
      uint32_t start, len, page;
    } muxed[] = {
        {"DriveState", kStatusDriveStateByte * 8u, 8, 0},
        {"FaultCode", kStatusFaultCodeByte * 8u, 8, 0},
        {"TorqueLimitActive", kStatusActiveLimitsByte * 8u + 0, 1, 0},
        {"VelocityLimitActive", kStatusActiveLimitsByte * 8u + 1, 1, 0},
        {"PositionLimitActive", kStatusActiveLimitsByte * 8u + 2, 1, 0},
        {"MissedCycles", kStatusMissedCyclesByte * 8u, 8, 0},
        {"RejectedFrames", kStatusRejectedFramesByte * 8u, 8, 0},
        {"WakeLatencyP99", kStatusWakeP99Byte * 8u, 16, 1},
        {"WakeLatencyMax", kStatusWakeMaxByte * 8u, 16, 1},
        {"ComputeMax", kStatusComputeMaxByte * 8u, 16, 1},
    };
    for (const auto& x : muxed) {
      layout(t, x.name, x.start, x.len, false);
      ASSERT_NE(t.signal(x.name), nullptr);
      EXPECT_EQ(t.signal(x.name)->multiplexer_value, x.page) << x.name;
    }
    EXPECT_EQ(t.signal("WakeLatencyP99")->unit, "us");

    const Message& e = msg(jname("EMCY", n));
    layout(e, "ErrorCode", kEmcyErrorCodeByte * 8, 16, false);
    layout(e, "ErrorRegister", kEmcyErrorRegisterByte * 8, 8, false);
    layout(e, "FaultCode", kEmcyFaultCodeByte * 8, 8, false);
    layout(e, "Cycle", kEmcyCycleByte * 8, 8, false);
    layout(e, "Detail", kEmcyDetailByte * 8, 24, false);
    layout(msg(jname("HEARTBEAT", n)), "NmtState", kHeartbeatStateByte * 8, 8, false);
  }
}

// VAL_ descriptions are the enums' to_string names, entry for entry.
template <typename E>
void values_match(const Message& m, const char* signal, std::initializer_list<E> all) {
  const Signal* s = m.signal(signal);
  ASSERT_NE(s, nullptr) << m.name << "." << signal;
  EXPECT_EQ(s->value_table.size(), all.size()) << m.name << "." << signal;
  for (E v : all) {
    const int64_t raw = static_cast<int64_t>(v);
    auto it = s->value_table.find(raw);
    ASSERT_NE(it, s->value_table.end()) << m.name << "." << signal << " " << raw;
    EXPECT_EQ(it->second, to_string(v)) << m.name << "." << signal << " " << raw;
  }
}

TEST(DbcAgreement, ValueTablesAreTheEnumNames) {
  const auto faults = {FaultCode::kNone,
                       FaultCode::kSensorTimeout,
                       FaultCode::kSensorInvalid,
                       FaultCode::kNonFinite,
                       FaultCode::kPositionLimit,
                       FaultCode::kVelocityLimit,
                       FaultCode::kSyncLost,
                       FaultCode::kBusOff,
                       FaultCode::kTimingOverrun,
                       FaultCode::kEncoderFault,
                       FaultCode::kTorqueSensorFault,
                       FaultCode::kSensorFrozen,
                       FaultCode::kDuplicateNode};
  ASSERT_EQ(faults.size(), kFaultCodeMax + 1u);
  values_match(
      msg("NMT"), "Command",
      {NmtCommand::kStart, NmtCommand::kStop, NmtCommand::kEnterPreOperational,
       NmtCommand::kResetNode, NmtCommand::kResetCommunication, NmtCommand::kEnterIdentification});
  for (int n = 1; n <= kDbcNodes; ++n) {
    const Message& t = msg(jname("STATUS", n));
    values_match(t, "Page", {StatusPage::kDrive, StatusPage::kTiming});
    values_match(t, "DriveState",
                 {DriveState::kNotReady, DriveState::kSwitchOnDisabled,
                  DriveState::kReadyToSwitchOn, DriveState::kOperationEnabled,
                  DriveState::kFaultReaction, DriveState::kFault, DriveState::kIdentification});
    values_match(t, "FaultCode", faults);
    const Message& e = msg(jname("EMCY", n));
    values_match(e, "FaultCode", faults);
    values_match(e, "ErrorCode",
                 {EmcyCode::kNoError, EmcyCode::kSoftware, EmcyCode::kSoftwareInternal,
                  EmcyCode::kSensor, EmcyCode::kCommunication, EmcyCode::kLifeguard,
                  EmcyCode::kBusOffRecovered, EmcyCode::kCanIdCollision, EmcyCode::kProtocol,
                  EmcyCode::kVelocityController, EmcyCode::kPositionController});
    values_match(
        msg(jname("HEARTBEAT", n)), "NmtState",
        {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational});
  }
}

// ---- signal-by-signal agreement of encoded frames ---------------------------------

// Small deterministic generator for the sweep part of each test.
struct Lcg {
  uint64_t s = 0x9E3779B97F4A7C15ull;
  uint32_t next() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(s >> 33);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * (next() / 2147483648.0); }
};

// `in` encoded for the node into *f and decoded back into *out, both in full.
template <typename Msg, typename Encode, typename Decode>
void round_trip(uint8_t node, const Msg& in, Encode encode, Decode decode, CanFrame* f, Msg* out) {
  ASSERT_TRUE(written(encode(node, in, f, kClassic)));
  ASSERT_EQ(decode(*f, node, out, kClassic), DecodeResult::kOk);
}

// Case i = 0 .. cases-1 of every node's message of this kind; a fatal failure
// ends the run as in a plain loop.
template <typename Case>
void for_each_node_and_case(const char* kind, int cases, Case one) {
  for (int n = 1; n <= kDbcNodes; ++n) {
    const Message& m = msg(jname(kind, n));
    for (int i = 0; i < cases; ++i) {
      one(static_cast<uint8_t>(n), m, i);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(DbcAgreement, SensorFrames) {
  const double pmax = kPositionMaxCounts * kPositionLsbRad;
  const double tmax = kJointTorqueMaxCounts * kJointTorqueLsbNm;
  Lcg rng;
  for_each_node_and_case("SENSOR", 64, [&](uint8_t node, const Message& m, int i) {
    SensorMsg in;
    const double edge_p[] = {0.0, pmax, -pmax, 70.0, -70.0};
    const double edge_t[] = {0.0, tmax, -tmax, 40.0, -40.0};
    in.position_rad = i < 5 ? edge_p[i] : rng.uniform(-66, 66);
    in.joint_torque_nm = i < 5 ? edge_t[i] : rng.uniform(-33, 33);
    in.cycle = static_cast<uint8_t>(i < 2 ? i * 255 : rng.next());
    in.alive = static_cast<uint8_t>(i % 16);
    in.encoder_fault = i & 1;
    in.torque_sensor_fault = i & 2;
    in.amp_watchdog = i & 4;
    CanFrame f;
    SensorMsg out;
    ASSERT_NO_FATAL_FAILURE(round_trip(node, in, encode_sensor, decode_sensor, &f, &out));
    agree(m, f,
          {{"Position", {out.position_rad, kPositionLsbRad / 2}},
           {"JointTorque", {out.joint_torque_nm, kJointTorqueLsbNm / 2}},
           {"Cycle", exact(out.cycle)},
           {"AliveCounter", exact(out.alive)},
           {"EncoderFault", exact(out.encoder_fault)},
           {"TorqueSensorFault", exact(out.torque_sensor_fault)},
           {"AmpWatchdog", exact(out.amp_watchdog)},
           {"Crc", exact(f.data[kSensorCrcByte])}});
    // The DBC's physical value is exactly counts * LSB, as the codec's.
    EXPECT_EQ(dbc::find(dbc::decode(m, f.data, f.len), "Position")->physical, out.position_rad);
  });
}

TEST(DbcAgreement, CommandFrames) {
  const double tmax = kMotorTorqueMaxCounts * kMotorTorqueLsbNm;
  Lcg rng;
  for_each_node_and_case("COMMAND", 64, [&](uint8_t node, const Message& m, int i) {
    CommandMsg in;
    const double edge[] = {0.0, tmax, -tmax, 1.0, -1.0};
    in.motor_torque_nm = i < 5 ? edge[i] : rng.uniform(-0.7, 0.7);
    in.cycle = static_cast<uint8_t>(rng.next());
    in.alive = static_cast<uint8_t>(15 - i % 16);
    in.torque_enable = i & 1;
    CanFrame f;
    CommandMsg out;
    ASSERT_NO_FATAL_FAILURE(round_trip(node, in, encode_command, decode_command, &f, &out));
    agree(m, f,
          {{"MotorTorque", {out.motor_torque_nm, kMotorTorqueLsbNm / 2}},
           {"Cycle", exact(out.cycle)},
           {"AliveCounter", exact(out.alive)},
           {"TorqueEnable", exact(out.torque_enable)},
           {"Crc", exact(f.data[kCommandCrcByte])}});
  });
}

TEST(DbcAgreement, StatusFramesBothPages) {
  Lcg rng;
  for_each_node_and_case("STATUS", 32, [&](uint8_t node, const Message& m, int i) {
    StatusMsg in;
    in.alive = static_cast<uint8_t>(i % 16);
    in.page = (i & 1) ? StatusPage::kTiming : StatusPage::kDrive;
    in.drive.state = static_cast<DriveState>(rng.next() % (kDriveStateMax + 1));
    in.drive.fault = static_cast<FaultCode>(rng.next() % (kFaultCodeMax + 1));
    in.drive.active_limits = static_cast<uint8_t>(rng.next() & kStatusActiveLimitsMask);
    in.drive.missed_cycles = i == 0 ? 1000 : rng.next() % 256;
    in.drive.rejected_frames = rng.next() % 300;
    in.timing.wake_latency_p99_us = i == 1 ? 100000 : rng.next() % 65536;
    in.timing.wake_latency_max_us = rng.next() % 70000;
    in.timing.compute_max_us = rng.next() % 65536;
    CanFrame f;
    StatusMsg out;
    ASSERT_NO_FATAL_FAILURE(round_trip(node, in, encode_status, decode_status, &f, &out));
    Expected want = {{"Page", exact(static_cast<double>(out.page))},
                     {"AliveCounter", exact(out.alive)},
                     {"Crc", exact(f.data[kStatusCrcByte])}};
    if (out.page == StatusPage::kDrive) {
      want["DriveState"] = exact(static_cast<double>(out.drive.state));
      want["FaultCode"] = exact(static_cast<double>(out.drive.fault));
      want["TorqueLimitActive"] = exact((out.drive.active_limits & 1) != 0);
      want["VelocityLimitActive"] = exact((out.drive.active_limits & 2) != 0);
      want["PositionLimitActive"] = exact((out.drive.active_limits & 4) != 0);
      want["MissedCycles"] = exact(out.drive.missed_cycles);
      want["RejectedFrames"] = exact(out.drive.rejected_frames);
    } else {
      want["WakeLatencyP99"] = exact(out.timing.wake_latency_p99_us);
      want["WakeLatencyMax"] = exact(out.timing.wake_latency_max_us);
      want["ComputeMax"] = exact(out.timing.compute_max_us);
    }
    agree(m, f, want);
  });
}

TEST(DbcAgreement, EmcyHeartbeatNmtSyncFrames) {
  Lcg rng;
  for (int n = 1; n <= kDbcNodes; ++n) {
    const uint8_t node = static_cast<uint8_t>(n);
    for (int i = 0; i <= kFaultCodeMax; ++i) {
      EmcyMsg in;
      in.fault = static_cast<FaultCode>(i);
      in.error_code = static_cast<uint16_t>(emcy_code_for(in.fault));
      in.error_register = error_register_for(in.fault);
      in.cycle = static_cast<uint8_t>(rng.next());
      in.detail = i == 0 ? kEmcyDetailMax : rng.next() % (kEmcyDetailMax + 1);
      CanFrame f;
      EmcyMsg out;
      ASSERT_NO_FATAL_FAILURE(round_trip(node, in, encode_emcy, decode_emcy, &f, &out));
      agree(msg(jname("EMCY", n)), f,
            {{"ErrorCode", exact(out.error_code)},
             {"ErrorRegister", exact(out.error_register)},
             {"FaultCode", exact(static_cast<double>(out.fault))},
             {"Cycle", exact(out.cycle)},
             {"Detail", exact(out.detail)}});
    }
    for (NmtState s : {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational,
                       NmtState::kPreOperational}) {
      CanFrame f;
      ASSERT_TRUE(written(encode_heartbeat(node, HeartbeatMsg{s}, &f)));
      agree(msg(jname("HEARTBEAT", n)), f, {{"NmtState", exact(static_cast<double>(s))}});
    }
  }
  for (NmtCommand c : {NmtCommand::kStart, NmtCommand::kStop, NmtCommand::kEnterPreOperational,
                       NmtCommand::kResetNode, NmtCommand::kResetCommunication}) {
    for (uint8_t node : {uint8_t{0}, uint8_t{6}, uint8_t{63}}) {
      CanFrame f;
      ASSERT_TRUE(written(encode_nmt(NmtMsg{c, node}, &f)));
      agree(msg("NMT"), f, {{"Command", exact(static_cast<double>(c))}, {"Node", exact(node)}});
    }
  }
  // The 32-bit counter must come out of the DBC exactly, raw and physical,
  // with no sign extension at bit 31.
  const Signal* counter = msg("SYNC").signal("Counter");
  ASSERT_NE(counter, nullptr);
  for (uint32_t c : {0u, 1u, 128u, 255u, 256u, 65535u, 65536u, 0x00FFFFFFu, 0x01000000u,
                     0x12345678u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFEu, 0xFFFFFFFFu}) {
    CanFrame f;
    ASSERT_TRUE(written(encode_sync(SyncMsg{c}, &f)));
    agree(msg("SYNC"), f, {{"Counter", exact(c)}});
    const auto v = dbc::decode(msg("SYNC"), f.data, f.len);
    const dbc::SignalValue* sv = dbc::find(v, "Counter");
    ASSERT_NE(sv, nullptr);
    EXPECT_EQ(sv->raw, static_cast<int64_t>(c));
    EXPECT_EQ(sv->physical, static_cast<double>(c));
    EXPECT_LE(sv->physical, counter->maximum);
    EXPECT_GE(sv->physical, counter->minimum);
  }
}

}  // namespace
}  // namespace mrm
