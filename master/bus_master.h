// SPDX-License-Identifier: Apache-2.0
// The NMT manager, heartbeat consumer and EMCY watch of mrm-master: the bus
// master's state of one arm, without I/O of its own but the CAN port it
// sends NMT commands through. Fed every frame of the bus (hrt_on_frame) and
// polled once per period or whenever the bus is quiet (hrt_poll):
//   wait-boot  every configured node (1..N) has sent a heartbeat;
//   starting   node 1, then 2, ...: NMT start once the node has answered a
//              SYNC (its COMMAND), next node once its heartbeat says
//              operational (start_timeout_ns each);
//   running    every node operational;
//   halted     a policy fired: a lost node (no frame for node_timeout_ns,
//              or a boot-up heartbeat in the middle of operation), a fault
//              (an EMCY with a fault code) or a start that timed out. The
//              policy sends every node to pre-operational (the amplifiers
//              hear torque off each cycle), or stops them (NMT stop), or
//              only records it (ignore).
// Two nodes with one id: the master counts each node's COMMANDs per SYNC;
// two or more different answers to one SYNC in kDuplicateCycles cycles in a
// row halt (the same frame again is a bus duplicate or a replay: two nodes
// sending the same bits command the same, and the joints see each other:
// firmware/module/joint_module.h)
// the arm (the on-fault policy) naming the node (kDuplicate). The joints see
// it too (firmware/module/joint_module.h: kDuplicateNode).
// Blame: in lock-step the master's SYNC waits for a silent node's COMMAND,
// so the other joints' SYNC watchdogs fire (EMCY sync_lost) before the silent
// node's timeout: a sync_lost EMCY while a node has not answered the open
// cycle halts the arm naming that node as lost (the longest silent first),
// not the reporter.
// Liveness is "any frame from the node": its cyclic COMMAND and its
// heartbeat both count, so a slow lock-step cycle is not a lost node.
// What happened goes out as MasterEvent records through a lock-free ring.
//
// HARD-REAL-TIME: the hrt_ functions allocate nothing, take no lock and do no
// I/O but port->hrt_send().
#pragma once

#include "firmware/control/param_table.h"

#include <cstdint>

#include "firmware/ports/can_port.h"
#include "firmware/protocol/codec.h"
#include "firmware/util/spsc_ring.h"

namespace mrm::master {

constexpr int kMaxNodes = 63;
// Cycles in a row with two answers to one SYNC from one node: a duplicate id.
constexpr uint32_t kDuplicateCycles = 3;

// clang-format off
#define MRM_MASTER_POLICIES(C) \
  C(kPreopAll, "preop-all")    \
  C(kStopAll, "stop-all")      \
  C(kIgnore, "ignore")
// clang-format on
MRM_PARAM_ENUM(Policy, MRM_MASTER_POLICIES)
inline bool parse_policy(const char* s, Policy* out) noexcept { return parse_enum(s, out); }

struct MasterOptions {
  int nodes = 2;                             // node ids 1..nodes
  int64_t node_timeout_ns = 500'000'000;     // no frame from a node this long: lost
  int64_t start_timeout_ns = 2'000'000'000;  // NMT start -> operational heartbeat
  Policy on_lost = Policy::kPreopAll;
  Policy on_fault = Policy::kPreopAll;
  BusFormat format = BusFormat::kClassic;  // the bench's bus (bus.format): frames sent and taken
};

// What the bus says about one node (heartbeat, STATUS, EMCY, COMMAND).
struct NodeState {
  bool seen = false;  // any frame of this node
  bool heartbeat = false;
  NmtState nmt = NmtState::kBootUp;
  int64_t last_frame_ns = 0;
  bool answered = false;  // a COMMAND since its last boot-up
  uint32_t command_cycle = 0;
  bool command_open = false;   // a COMMAND for the master's open cycle
  uint32_t open_commands = 0;  // different COMMANDs for the open cycle (1 expected)
  CanFrame open_command;       // the first of them
  uint32_t double_streak = 0;  // cycles in a row with two or more
  uint64_t double_cycles = 0;  // cycles with two or more, in all
  bool lost = false;
  bool start_sent = false;
  bool have_status = false;
  StatusDrive drive;
  StatusTiming timing;
  bool have_emcy = false;
  EmcyMsg last_emcy;
  bool have_contact = false;  // a CONTACT frame: the joint felt a contact
  ContactMsg last_contact;
  uint64_t heartbeats = 0, commands = 0, emcys = 0, bad_frames = 0, contacts = 0;
};

// clang-format off
#define MRM_MASTER_PHASES(C) \
  C(kWaitBoot, "wait-boot")  \
  C(kStarting, "starting")   \
  C(kRunning, "running")     \
  C(kHalted, "halted")
// clang-format on
MRM_PARAM_ENUM(Phase, MRM_MASTER_PHASES)

struct MasterEvent {
  enum Kind : uint8_t {
    kBooted,       // first heartbeat (a = NMT state)
    kStartSent,    // NMT start to node
    kOperational,  // node's heartbeat says operational
    kArmOperational,
    kLost,          // no frame for node_timeout (detail = ms since last)
    kRebooted,      // boot-up heartbeat during operation
    kEmcy,          // code, a = fault, detail
    kStartTimeout,  // no operational heartbeat within start_timeout
    kPolicy,        // a = Policy applied, node = cause node
    kDuplicate,     // two COMMANDs per SYNC (detail = cycles in a row): a duplicate node id
  } kind;
  uint8_t node = 0;
  uint8_t a = 0;
  uint16_t code = 0;
  uint32_t detail = 0;
  uint32_t cycle = 0;
  int64_t t_ns = 0;
};
using EventRing = SpscRing<MasterEvent, 256>;

class BusMaster {
 public:
  // `port` may be null: an observer (mrm-master status) that never sends.
  BusMaster(const MasterOptions& options, CanPort* port, EventRing* events) noexcept;

  void hrt_on_frame(const CanFrame& f, int64_t now_ns) noexcept;
  // Advances the start sequence and, when `bus_quiet` (the receive queue is
  // drained: nothing pending could still prove a node alive), the node
  // timeouts; applies the policies.
  void hrt_poll(int64_t now_ns, bool bus_quiet) noexcept;
  // The cycle the next COMMANDs answer (the SYNC just sent).
  void hrt_open_cycle(uint32_t cycle) noexcept;
  // Every node that is not lost answered the open cycle.
  bool hrt_all_commands() const noexcept;
  bool hrt_all_booted() const noexcept;
  // NMT to every node (node 0): leaving, or a policy.
  void hrt_send_nmt_all(NmtCommand c) noexcept;

  Phase phase() const noexcept { return phase_; }
  const NodeState& node(int id) const noexcept { return nodes_[id - 1]; }
  const MasterOptions& options() const noexcept { return opt_; }
  uint64_t nmt_tx_failures() const noexcept { return nmt_tx_failures_; }
  // The cause of a halt (0: none).
  uint8_t halt_node() const noexcept { return halt_node_; }
  MasterEvent::Kind halt_reason() const noexcept { return halt_reason_; }

 private:
  void hrt_event(MasterEvent::Kind k, uint8_t node, int64_t now, uint8_t a = 0, uint16_t code = 0,
                 uint32_t detail = 0) noexcept;
  void hrt_halt(MasterEvent::Kind why, Policy p, uint8_t node, int64_t now) noexcept;
  void hrt_send_nmt(NmtCommand c, uint8_t node) noexcept;
  // A sync_lost EMCY from `reporter`: the node the lock-step SYNC waits for
  // (silent longest) is the cause; lost and halted for. False: none.
  bool hrt_blame_silent(uint8_t reporter, int64_t now) noexcept;
  bool configured(uint8_t node) const noexcept { return node >= 1 && node <= opt_.nodes; }

  MasterOptions opt_;
  CanPort* port_;
  EventRing* events_;
  NodeState nodes_[kMaxNodes];
  Phase phase_ = Phase::kWaitBoot;
  uint32_t cycle_ = 0;
  int next_start_ = 0;  // 0-based index of the node being started
  int64_t start_sent_ns_ = 0;
  uint64_t nmt_tx_failures_ = 0;
  uint8_t halt_node_ = 0;
  MasterEvent::Kind halt_reason_ = MasterEvent::kPolicy;
};

}  // namespace mrm::master
