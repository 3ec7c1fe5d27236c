// SPDX-License-Identifier: Apache-2.0
// mrm-master's state machine (master/bus_master.h) without a bus:
// frames as the joint modules send them, NMT as the master sends it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "firmware/protocol/codec.h"
#include "master/bus_master.h"
#include "master/status_view.h"
#include "tests/support/capture_port.h"

namespace mrm::master {
namespace {

constexpr int64_t kMs = 1'000'000;

CanFrame heartbeat(uint8_t node, NmtState s) {
  CanFrame f;
  encode_heartbeat(node, HeartbeatMsg{s}, &f);
  return f;
}
CanFrame command(uint8_t node, uint32_t cycle) {
  CanFrame f;
  CommandMsg m;
  m.cycle = cycle_byte(cycle);
  m.alive = static_cast<uint8_t>(cycle & 0xF);
  encode_command(node, m, &f);
  return f;
}
CanFrame emcy(uint8_t node, FaultCode fault) {
  CanFrame f;
  EmcyMsg m;
  m.fault = fault;
  m.error_code = static_cast<uint16_t>(emcy_code_for(fault));
  m.error_register = error_register_for(fault);
  encode_emcy(node, m, &f);
  return f;
}

std::vector<NmtMsg> nmt_sent(const test::CapturePort& p) {
  std::vector<NmtMsg> out;
  for (const CanFrame& f : p.of(MessageType::kNmt)) {
    NmtMsg m;
    EXPECT_EQ(decode_nmt(f, &m), DecodeResult::kOk);
    out.push_back(m);
  }
  return out;
}

struct Arm {
  explicit Arm(MasterOptions o = {}) : master(o, &port, &events) {}
  // Both nodes boot, answer SYNC 0 and are started in order.
  void start(int64_t t) {
    master.hrt_on_frame(heartbeat(1, NmtState::kPreOperational), t);
    master.hrt_on_frame(heartbeat(2, NmtState::kPreOperational), t);
    master.hrt_poll(t, true);
    master.hrt_open_cycle(0);
    master.hrt_on_frame(command(1, 0), t);
    master.hrt_on_frame(command(2, 0), t);
    master.hrt_poll(t, false);
    master.hrt_on_frame(heartbeat(1, NmtState::kOperational), t);
    master.hrt_poll(t, false);
    master.hrt_on_frame(heartbeat(2, NmtState::kOperational), t);
    master.hrt_poll(t, false);
  }
  test::CapturePort port;
  EventRing events;
  BusMaster master;
};

// The defaults but the policy on a fault EMCY.
MasterOptions OnFault(Policy p) {
  MasterOptions o;
  o.on_fault = p;
  return o;
}

TEST(BusMaster, StartsEveryNodeInOrderOnceItAnsweredASync) {
  Arm a;
  a.master.hrt_on_frame(heartbeat(2, NmtState::kBootUp), 0);
  a.master.hrt_poll(0, true);
  EXPECT_EQ(a.master.phase(), Phase::kWaitBoot);  // node 1 still missing
  a.master.hrt_on_frame(heartbeat(1, NmtState::kPreOperational), kMs);
  a.master.hrt_poll(kMs, true);
  EXPECT_EQ(a.master.phase(), Phase::kStarting);
  EXPECT_TRUE(nmt_sent(a.port).empty());  // no sample yet: no start
  a.master.hrt_open_cycle(0);
  a.master.hrt_on_frame(command(2, 0), 2 * kMs);
  EXPECT_FALSE(a.master.hrt_all_commands());
  a.master.hrt_on_frame(command(1, 0), 2 * kMs);
  EXPECT_TRUE(a.master.hrt_all_commands());
  a.master.hrt_poll(2 * kMs, false);
  a.master.hrt_poll(2 * kMs, false);  // node 1 not operational yet: node 2 waits
  std::vector<NmtMsg> nmt = nmt_sent(a.port);
  ASSERT_EQ(nmt.size(), 1u);
  EXPECT_EQ(nmt[0].command, NmtCommand::kStart);
  EXPECT_EQ(nmt[0].node, 1);
  a.master.hrt_on_frame(heartbeat(1, NmtState::kOperational), 3 * kMs);
  a.master.hrt_poll(3 * kMs, false);
  nmt = nmt_sent(a.port);
  ASSERT_EQ(nmt.size(), 2u);
  EXPECT_EQ(nmt[1].node, 2);
  a.master.hrt_on_frame(heartbeat(2, NmtState::kOperational), 4 * kMs);
  a.master.hrt_poll(4 * kMs, false);
  EXPECT_EQ(a.master.phase(), Phase::kRunning);
}

TEST(BusMaster, ALostNodeSendsEveryNodeToPreOperational) {
  MasterOptions o;
  o.node_timeout_ns = 100 * kMs;
  Arm a(o);
  a.start(0);
  ASSERT_EQ(a.master.phase(), Phase::kRunning);
  a.port.clear();
  a.master.hrt_open_cycle(1);                       // SYNC 1 went out
  a.master.hrt_on_frame(command(1, 1), 150 * kMs);  // node 1 alive, node 2 silent
  a.master.hrt_poll(150 * kMs, false);              // frames pending: no verdict
  EXPECT_EQ(a.master.phase(), Phase::kRunning);
  a.master.hrt_poll(150 * kMs, true);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_TRUE(a.master.node(2).lost);
  EXPECT_FALSE(a.master.node(1).lost);
  EXPECT_EQ(a.master.halt_node(), 2);
  const std::vector<NmtMsg> nmt = nmt_sent(a.port);
  ASSERT_EQ(nmt.size(), 1u);
  EXPECT_EQ(nmt[0].command, NmtCommand::kEnterPreOperational);
  EXPECT_EQ(nmt[0].node, 0);
  // A lost node's COMMAND is not waited for any more.
  a.master.hrt_open_cycle(2);
  a.master.hrt_on_frame(command(1, 2), 160 * kMs);
  EXPECT_TRUE(a.master.hrt_all_commands());
}

// Lock-step: node 2 dies after cycle 1 opened; node 1 answered it and waits
// for SYNC 2, which the master holds back for node 2's COMMAND. Both are then
// silent for longer than the timeout, node 1 even a little longer: only the
// node that owes the COMMAND is lost (the policy's cause), whatever the order.
TEST(BusMaster, InLockStepOnlyTheNodeThatOwesTheCommandIsLost) {
  MasterOptions o;
  o.node_timeout_ns = 100 * kMs;
  Arm a(o);
  a.start(0);
  a.master.hrt_open_cycle(1);
  a.master.hrt_on_frame(command(2, 0), 5 * kMs);  // node 2's last frame
  a.master.hrt_on_frame(command(1, 1), 1 * kMs);  // node 1 answered the open cycle, earlier
  ASSERT_FALSE(a.master.hrt_all_commands());
  a.master.hrt_poll(200 * kMs, true);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_TRUE(a.master.node(2).lost);
  EXPECT_FALSE(a.master.node(1).lost);
  EXPECT_EQ(a.master.halt_node(), 2);
}

TEST(BusMaster, AFaultEmcyStopsEveryNodeUnderStopAll) {
  Arm a(OnFault(Policy::kStopAll));
  a.start(0);
  a.port.clear();
  a.master.hrt_on_frame(emcy(1, FaultCode::kNone), kMs);  // an error reset is no fault
  a.master.hrt_poll(kMs, true);
  EXPECT_EQ(a.master.phase(), Phase::kRunning);
  a.master.hrt_on_frame(emcy(2, FaultCode::kSensorInvalid), 2 * kMs);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_EQ(a.master.node(2).last_emcy.fault, FaultCode::kSensorInvalid);
  const std::vector<NmtMsg> nmt = nmt_sent(a.port);
  ASSERT_EQ(nmt.size(), 1u);
  EXPECT_EQ(nmt[0].command, NmtCommand::kStop);
}

TEST(BusMaster, IgnoreLogsTheFaultAndKeepsRunning) {
  Arm a(OnFault(Policy::kIgnore));
  a.start(0);
  a.port.clear();
  a.master.hrt_on_frame(emcy(1, FaultCode::kSensorTimeout), kMs);
  EXPECT_EQ(a.master.phase(), Phase::kRunning);
  EXPECT_TRUE(nmt_sent(a.port).empty());
  EXPECT_EQ(a.master.node(1).emcys, 1u);
}

TEST(BusMaster, ANodeThatRebootsInOperationIsLost) {
  Arm a;
  a.start(0);
  a.port.clear();
  a.master.hrt_on_frame(heartbeat(1, NmtState::kBootUp), kMs);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_EQ(a.master.halt_reason(), MasterEvent::kRebooted);
  ASSERT_EQ(nmt_sent(a.port).size(), 1u);
}

TEST(BusMaster, AStartWithoutOperationalHeartbeatTimesOut) {
  MasterOptions o;
  o.start_timeout_ns = 50 * kMs;
  Arm a(o);
  a.master.hrt_on_frame(heartbeat(1, NmtState::kPreOperational), 0);
  a.master.hrt_on_frame(heartbeat(2, NmtState::kPreOperational), 0);
  a.master.hrt_poll(0, true);
  a.master.hrt_open_cycle(0);
  a.master.hrt_on_frame(command(1, 0), 0);
  a.master.hrt_on_frame(command(2, 0), 0);
  a.master.hrt_poll(0, false);  // start node 1
  a.master.hrt_on_frame(command(1, 1), 60 * kMs);
  a.master.hrt_on_frame(command(2, 1), 60 * kMs);
  a.master.hrt_poll(60 * kMs, true);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_EQ(a.master.halt_reason(), MasterEvent::kStartTimeout);
  EXPECT_EQ(a.master.halt_node(), 1);
}

TEST(BusMaster, EventsNameWhatHappened) {
  Arm a;
  a.start(0);
  MasterEvent e;
  std::vector<MasterEvent::Kind> kinds;
  while (a.events.hrt_pop(&e)) kinds.push_back(e.kind);
  const std::vector<MasterEvent::Kind> expected = {
      MasterEvent::kBooted,        MasterEvent::kBooted,    MasterEvent::kStartSent,
      MasterEvent::kOperational,   MasterEvent::kStartSent, MasterEvent::kOperational,
      MasterEvent::kArmOperational};
  EXPECT_EQ(kinds, expected);
}

// Two nodes with id 1: each SYNC gets two different COMMANDs from node 1.
// Three cycles in a row halt the arm naming node 1; the same frame twice (a
// bus duplicate) is one answer, and a double answer now and then no halt.
TEST(BusMaster, TwoDifferentAnswersToOneSyncInThreeCyclesAreADuplicateId) {
  Arm a;
  a.start(0);
  for (uint32_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(a.master.phase(), Phase::kRunning) << k;
    a.master.hrt_open_cycle(k);
    a.master.hrt_on_frame(command(1, k), k * kMs);
    a.master.hrt_on_frame(command(2, k), k * kMs);
    CanFrame other;  // the other controller's: its own torque and alive count
    ASSERT_TRUE(written(encode_command(1, CommandMsg{0.002, cycle_byte(k), 0, true}, &other)));
    a.master.hrt_on_frame(other, k * kMs);
  }
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_EQ(a.master.halt_node(), 1);
  EXPECT_EQ(a.master.halt_reason(), MasterEvent::kDuplicate);
  EXPECT_EQ(a.master.node(1).double_cycles, 3u);
  EXPECT_EQ(a.master.node(2).double_cycles, 0u);
  MasterEvent e;
  std::string said;
  while (a.events.hrt_pop(&e)) said += describe(e) + "\n";
  EXPECT_NE(said.find("node 1: two COMMANDs per SYNC in 3 cycles in a row: two nodes have id 1"),
            std::string::npos)
      << said;
}

TEST(BusMaster, ABusDuplicateOrAnOccasionalDoubleIsNoDuplicateId) {
  Arm a;
  a.start(0);
  for (uint32_t k = 1; k <= 40; ++k) {
    a.master.hrt_open_cycle(k);
    const CanFrame f = command(1, k);
    a.master.hrt_on_frame(f, k * kMs);
    a.master.hrt_on_frame(f, k * kMs);  // netem duplicate: the same frame
    if (k % 2 == 0) {                   // a re-run after a late SYNC (real time), say
      CanFrame again;
      ASSERT_TRUE(written(encode_command(1, CommandMsg{0.001, cycle_byte(k), 0, true}, &again)));
      a.master.hrt_on_frame(again, k * kMs);
    }
    a.master.hrt_on_frame(command(2, k), k * kMs);
  }
  EXPECT_EQ(a.master.phase(), Phase::kRunning);
  EXPECT_EQ(a.master.node(1).double_cycles, 20u);
}

// Lock-step, the shipped timeouts: node 2 dies, the master's SYNC waits for
// its COMMAND, and node 1's SYNC watchdog fires first (EMCY sync_lost). The
// halt names node 2, lost, not the reporter; with every node answered the
// EMCY is the reporter's own.
TEST(BusMaster, ASyncLostEmcyBlamesTheNodeTheSyncWaitsFor) {
  Arm a;
  a.start(0);
  a.master.hrt_open_cycle(1);
  a.master.hrt_on_frame(command(1, 1), kMs);  // node 2 silent
  CanFrame lost = emcy(1, FaultCode::kSyncLost);
  a.master.hrt_on_frame(lost, 500 * kMs);
  EXPECT_EQ(a.master.phase(), Phase::kHalted);
  EXPECT_EQ(a.master.halt_node(), 2);
  EXPECT_EQ(a.master.halt_reason(), MasterEvent::kLost);
  EXPECT_TRUE(a.master.node(2).lost);
  EXPECT_FALSE(a.master.node(1).lost);

  Arm b;
  b.start(0);
  b.master.hrt_open_cycle(1);
  b.master.hrt_on_frame(command(1, 1), kMs);
  b.master.hrt_on_frame(command(2, 1), kMs);
  b.master.hrt_on_frame(lost, 500 * kMs);
  EXPECT_EQ(b.master.halt_node(), 1);
  EXPECT_EQ(b.master.halt_reason(), MasterEvent::kEmcy);
}

TEST(BusMaster, PolicyNamesParse) {
  Policy p;
  EXPECT_TRUE(parse_policy("stop-all", &p));
  EXPECT_EQ(p, Policy::kStopAll);
  EXPECT_FALSE(parse_policy("reboot", &p));
}

// A joint's CONTACT frames: the status table shows its last episode; a
// frame that fails its CRC is counted, not shown.
TEST(BusMaster, TheStatusTableShowsWhichJointFeltAContact) {
  Arm a;
  a.start(0);
  ContactMsg m;
  m.klass = 3;  // beating
  m.active = false;
  m.episode = 2;
  m.peak_torque_nm = 1.25;
  CanFrame f;
  ASSERT_EQ(encode_contact(2, m, &f), EncodeResult::kOk);
  CanFrame bad = f;
  bad.data[1] ^= 1;
  a.master.hrt_on_frame(bad, 10 * kMs);
  EXPECT_FALSE(a.master.node(2).have_contact);
  EXPECT_EQ(a.master.node(2).bad_frames, 1u);
  a.master.hrt_on_frame(f, 11 * kMs);
  ASSERT_TRUE(a.master.node(2).have_contact);
  EXPECT_EQ(a.master.node(2).contacts, 1u);
  EXPECT_FALSE(a.master.node(1).have_contact);
  char* text = nullptr;
  size_t len = 0;
  FILE* out = open_memstream(&text, &len);
  print_node_table(a.master, 12 * kMs, out);
  std::fclose(out);
  const std::string table(text, len);
  std::free(text);
  EXPECT_NE(table.find("#2 beating ended peak 1.25 Nm"), std::string::npos) << table;
}

}  // namespace
}  // namespace mrm::master
