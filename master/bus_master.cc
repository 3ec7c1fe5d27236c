// SPDX-License-Identifier: Apache-2.0
#include "master/bus_master.h"

#include <cstring>
#include <initializer_list>

namespace mrm::master {

namespace {
// HARD-REAL-TIME. Same length and bytes (a bus duplicate, a replay).
bool hrt_same_payload(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.len != b.len) return false;
  for (uint8_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}
}  // namespace

BusMaster::BusMaster(const MasterOptions& options, CanPort* port, EventRing* events) noexcept
    : opt_(options), port_(port), events_(events) {}

void BusMaster::hrt_event(MasterEvent::Kind k, uint8_t node, int64_t now, uint8_t a, uint16_t code,
                          uint32_t detail) noexcept {
  if (!events_) return;
  MasterEvent e{k, node, a, code, detail, cycle_, now};
  events_->hrt_push(e);  // full: dropped and counted by the ring, never waited for
}

void BusMaster::hrt_send_nmt(NmtCommand c, uint8_t node) noexcept {
  if (!port_) return;
  CanFrame f;
  if (!written(encode_nmt(NmtMsg{c, node}, &f, opt_.format))) return;
  // A full queue is retried a few times: an NMT command must not get lost.
  for (int i = 0; i < 100; ++i) {
    const CanTxResult r = port_->hrt_send(f);
    if (r == CanTxResult::kOk) return;
    if (r == CanTxResult::kError) break;
  }
  ++nmt_tx_failures_;
}

void BusMaster::hrt_send_nmt_all(NmtCommand c) noexcept { hrt_send_nmt(c, 0); }

void BusMaster::hrt_on_frame(const CanFrame& f, int64_t now) noexcept {
  if (!is_bus_frame(f, opt_.format)) return;
  const FrameKind k = classify(f.id);
  if (k.node < 1 || k.node > kMaxNodes) return;  // NMT, SYNC, unknown ids
  NodeState& n = nodes_[k.node - 1];
  switch (k.type) {
    case MessageType::kHeartbeat: {
      HeartbeatMsg m;
      if (decode_heartbeat(f, k.node, &m, opt_.format) != DecodeResult::kOk) {
        ++n.bad_frames;
        return;
      }
      const bool first = !n.heartbeat;
      ++n.heartbeats;
      n.heartbeat = true;
      const NmtState before = n.nmt;
      n.nmt = m.state;
      if (m.state == NmtState::kBootUp) n.answered = false;
      if (first && configured(k.node))
        hrt_event(MasterEvent::kBooted, k.node, now, uint8_t(m.state));
      if (!configured(k.node)) break;
      if (m.state == NmtState::kOperational && before != NmtState::kOperational)
        hrt_event(MasterEvent::kOperational, k.node, now);
      // A node that boots while the arm is started lost its state (a crash
      // and restart, a power cycle): it is lost to the arm.
      if (m.state == NmtState::kBootUp && !first &&
          (phase_ == Phase::kStarting || phase_ == Phase::kRunning)) {
        hrt_event(MasterEvent::kRebooted, k.node, now);
        hrt_halt(MasterEvent::kRebooted, opt_.on_lost, k.node, now);
      }
      break;
    }
    case MessageType::kCommand: {
      CommandMsg m;
      if (decode_command(f, k.node, &m, opt_.format) != DecodeResult::kOk) {
        ++n.bad_frames;
        return;
      }
      ++n.commands;
      n.answered = true;
      n.command_cycle = m.cycle;
      if (m.cycle != cycle_byte(cycle_)) break;
      n.command_open = true;
      if (n.open_commands == 0) {
        n.open_commands = 1;
        n.open_command = f;
      } else if (n.open_commands == 1 && hrt_same_payload(f, n.open_command)) {
        // The same frame again: a bus duplicate, a replay; one sender.
      } else if (++n.open_commands == 2) {  // a second, different answer to one SYNC
        ++n.double_cycles;
        if (++n.double_streak >= kDuplicateCycles && configured(k.node)) {
          hrt_event(MasterEvent::kDuplicate, k.node, now, 0, 0, n.double_streak);
          hrt_halt(MasterEvent::kDuplicate, opt_.on_fault, k.node, now);
        }
      }
      break;
    }
    case MessageType::kStatus: {
      StatusMsg m;
      if (decode_status(f, k.node, &m, opt_.format) != DecodeResult::kOk) {
        ++n.bad_frames;
        return;
      }
      n.have_status = true;
      if (m.page == StatusPage::kDrive) n.drive = m.drive;
      if (m.page == StatusPage::kTiming) n.timing = m.timing;
      break;
    }
    case MessageType::kEmcy: {
      EmcyMsg m;
      if (decode_emcy(f, k.node, &m, opt_.format) != DecodeResult::kOk) {
        ++n.bad_frames;
        return;
      }
      ++n.emcys;
      n.have_emcy = true;
      n.last_emcy = m;
      if (!configured(k.node)) break;
      hrt_event(MasterEvent::kEmcy, k.node, now, uint8_t(m.fault), m.error_code, m.detail);
      if (m.fault == FaultCode::kSyncLost && m.detail == 0) hrt_blame_silent(k.node, now);
      // An EMCY 0x0000 is the "error reset" after a reset-node: no fault.
      if (m.fault != FaultCode::kNone) hrt_halt(MasterEvent::kEmcy, opt_.on_fault, k.node, now);
      break;
    }
    case MessageType::kContact:  // the decoder writes only a frame it accepts
      if (decode_contact(f, k.node, &n.last_contact, opt_.format) == DecodeResult::kOk) {
        n.have_contact = true;
        ++n.contacts;
        break;
      }
      ++n.bad_frames;
      return;
    default:
      return;  // SENSOR frames are the modules'
  }
  n.seen = true;
  n.last_frame_ns = now;
  if (n.lost && configured(k.node)) n.lost = false;  // back: the status shows it, the halt stays
}

void BusMaster::hrt_halt(MasterEvent::Kind why, Policy p, uint8_t node, int64_t now) noexcept {
  if (phase_ == Phase::kHalted) return;  // first cause stays
  if (p == Policy::kIgnore) {
    hrt_event(MasterEvent::kPolicy, node, now, uint8_t(p));
    return;
  }
  if (p == Policy::kPreopAll) hrt_send_nmt_all(NmtCommand::kEnterPreOperational);
  if (p == Policy::kStopAll) hrt_send_nmt_all(NmtCommand::kStop);
  phase_ = Phase::kHalted;
  halt_node_ = node;
  halt_reason_ = why;
  hrt_event(MasterEvent::kPolicy, node, now, uint8_t(p));
}

bool BusMaster::hrt_blame_silent(uint8_t reporter, int64_t now) noexcept {
  if (phase_ != Phase::kStarting && phase_ != Phase::kRunning) return false;
  int silent = -1;
  for (int i = 0; i < opt_.nodes; ++i) {
    const NodeState& n = nodes_[i];
    if (i + 1 == reporter || !n.seen || n.lost || !n.answered || n.command_open) continue;
    if (silent < 0 || n.last_frame_ns < nodes_[silent].last_frame_ns) silent = i;
  }
  if (silent < 0) return false;  // every node answered: the reporter's own loss
  NodeState& n = nodes_[silent];
  n.lost = true;
  const uint8_t id = static_cast<uint8_t>(silent + 1);
  hrt_event(MasterEvent::kLost, id, now, 0, 0,
            static_cast<uint32_t>((now - n.last_frame_ns) / 1'000'000));
  hrt_halt(MasterEvent::kLost, opt_.on_lost, id, now);
  return true;
}

void BusMaster::hrt_open_cycle(uint32_t cycle) noexcept {
  cycle_ = cycle;
  for (int i = 0; i < opt_.nodes; ++i) {
    NodeState& n = nodes_[i];
    if (n.open_commands < 2) n.double_streak = 0;
    n.open_commands = 0;
    n.command_open = false;
  }
}

bool BusMaster::hrt_all_commands() const noexcept {
  for (int i = 0; i < opt_.nodes; ++i) {
    if (!nodes_[i].lost && !nodes_[i].command_open) return false;
  }
  return true;
}

bool BusMaster::hrt_all_booted() const noexcept {
  for (int i = 0; i < opt_.nodes; ++i) {
    if (!nodes_[i].heartbeat) return false;
  }
  return true;
}

void BusMaster::hrt_poll(int64_t now, bool bus_quiet) noexcept {
  if (phase_ == Phase::kWaitBoot && hrt_all_booted()) {
    phase_ = Phase::kStarting;
    next_start_ = 0;
  }
  if (phase_ == Phase::kStarting) {
    // In order: one node at a time, the next once this one is operational.
    while (next_start_ < opt_.nodes) {
      NodeState& n = nodes_[next_start_];
      const uint8_t id = static_cast<uint8_t>(next_start_ + 1);
      if (n.nmt == NmtState::kOperational) {
        ++next_start_;
        continue;
      }
      if (!n.start_sent) {
        if (!n.answered) break;  // its first sample first: the law starts from it
        hrt_send_nmt(NmtCommand::kStart, id);
        n.start_sent = true;
        start_sent_ns_ = now;
        hrt_event(MasterEvent::kStartSent, id, now);
        break;
      }
      if (bus_quiet && now - start_sent_ns_ > opt_.start_timeout_ns) {
        hrt_event(MasterEvent::kStartTimeout, id, now);
        hrt_halt(MasterEvent::kStartTimeout, opt_.on_fault, id, now);
      }
      break;
    }
    if (phase_ == Phase::kStarting && next_start_ >= opt_.nodes) {
      phase_ = Phase::kRunning;
      hrt_event(MasterEvent::kArmOperational, 0, now);
    }
  }
  if (!bus_quiet || phase_ == Phase::kWaitBoot) return;
  for (int i = 0; i < opt_.nodes; ++i) {
    NodeState& n = nodes_[i];
    // A node that has answered the open cycle waits for the master's next
    // SYNC: in lock-step, while the master waits for another node's COMMAND,
    // its silence is the master's doing, not a loss (blaming it raced the
    // really silent node for the policy's cause).
    if (!n.seen || n.lost || n.command_open || now - n.last_frame_ns <= opt_.node_timeout_ns) {
      continue;
    }
    n.lost = true;
    const uint8_t id = static_cast<uint8_t>(i + 1);
    hrt_event(MasterEvent::kLost, id, now, 0, 0,
              static_cast<uint32_t>((now - n.last_frame_ns) / 1'000'000));
    hrt_halt(MasterEvent::kLost, opt_.on_lost, id, now);
  }
}

}  // namespace mrm::master
