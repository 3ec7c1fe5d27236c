// SPDX-License-Identifier: Apache-2.0
#include "trace/resim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/ports/send_only_port.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "sim_bus/lockstep_runner.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

struct Out {
  CanFrame frame;
  uint32_t cycle = 0;  // SYNC counter it belongs to (the module's, or the log's last SYNC)
  int line = 0;        // recorded frames: line in the log
  int64_t ts_ns = 0;   // recorded frames: stamp in the log
};

// One joint's frames that resim compares: COMMAND, STATUS page 0, EMCY.
struct Streams {
  std::vector<Out> cmd, status, emcy;
};

bool is_drive_status(const CanFrame& f, uint8_t node) {
  StatusMsg s;
  return decode_status(f, node, &s, format_of(f)) == DecodeResult::kOk &&
         s.page == StatusPage::kDrive;
}

// Catches what the module sends.
class CapturePort final : public SendOnlyCanPort {
 public:
  CapturePort(uint8_t node, Streams* out) : node_(node), out_(out) {}
  void set_module(const module::JointModule* m) { m_ = m; }
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    if (f.flags & CanFrame::kFlagExtended) return CanTxResult::kOk;
    const Out o{f, m_->sync_cycle(), 0, 0};
    if (f.id == command_id(node_)) {
      out_->cmd.push_back(o);
    } else if (f.id == emcy_id(node_)) {
      out_->emcy.push_back(o);
    } else if (f.id == status_id(node_) && is_drive_status(f, node_)) {
      out_->status.push_back(o);
    }
    return CanTxResult::kOk;
  }

 private:
  uint8_t node_;
  Streams* out_;
  const module::JointModule* m_ = nullptr;
};

double torque_of(const CanFrame& f, uint8_t node) {
  CommandMsg m;
  if (decode_command(f, node, &m, format_of(f)) != DecodeResult::kOk) return std::nan("");
  return m.torque_enable ? m.motor_torque_nm : 0.0;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.len == b.len && a.flags == b.flags && std::memcmp(a.data, b.data, a.len) == 0;
}

std::string status_text(const Out* o, uint8_t node) {
  if (!o) return "(none)";
  StatusMsg s;
  if (decode_status(o->frame, node, &s, format_of(o->frame)) != DecodeResult::kOk)
    return "(undecodable)";
  char b[160];
  std::snprintf(b, sizeof b, "state=%s fault=%s held=%u rejected=%u limits=0x%02X",
                to_string(s.drive.state), to_string(s.drive.fault), s.drive.missed_cycles,
                s.drive.rejected_frames, s.drive.active_limits);
  return b;
}

bool same_status(const Out& a, const Out& b, uint8_t node) {
  StatusMsg x, y;
  if (decode_status(a.frame, node, &x, format_of(a.frame)) != DecodeResult::kOk ||
      decode_status(b.frame, node, &y, format_of(b.frame)) != DecodeResult::kOk)
    return false;
  return x.drive.state == y.drive.state && x.drive.fault == y.drive.fault &&
         x.drive.active_limits == y.drive.active_limits &&
         x.drive.missed_cycles == y.drive.missed_cycles &&
         x.drive.rejected_frames == y.drive.rejected_frames;
}

}  // namespace

ResimResult resim(std::string_view log_text, const ResimSpec& spec) {
  ResimResult res;
  const uint8_t node = static_cast<uint8_t>(spec.joint);
  const uint32_t cmd_id = command_id(node), sensor = sensor_id(node), st_id = status_id(node),
                 em_id = emcy_id(node);
  Streams produced, recorded;
  CapturePort port(node, &produced);
  const module::JointModuleConfig cfg =
      sim::joint_module_config(*spec.bench, *spec.situation, spec.joint - 1, spec.controller);
  module::JointModule m(cfg, &port);
  port.set_module(&m);
  m.boot();
  const module::SafetyParams& safety = spec.bench->safety;
  const int64_t sync_timeout_ns = static_cast<int64_t>(safety.sync_timeout_s * 1e9);
  const int64_t deadline_ns = static_cast<int64_t>(safety.sensor_deadline_s * 1e9);
  // Stamps are candump's receive times: the live joint's clock may read a
  // little differently over a deadline; 1 ms is far below every deadline.
  const int64_t slack_ns = 1'000'000;
  char line[320];

  // The latest SYNC the module handled, and the live joint's answer to it.
  bool seen_sync = false, timeout_reported = false;
  int64_t sync_log_ns = 0;
  size_t cmds_at_open = 0;  // COMMAND frames the module had sent when that SYNC opened its cycle
  bool answer_known = false, answered_silently = false, answer_held = false;
  size_t answer_index = 0;  // index of the answer among the COMMAND frames
  uint32_t log_cycle = 0;

  // After any module action: has the latest cycle run, and did it answer?
  auto settle_answer = [&] {
    if (!seen_sync || answer_known || answered_silently || m.cycle_pending()) return;
    if (produced.cmd.size() > cmds_at_open) {
      answer_known = true;
      answer_index = cmds_at_open;
    } else {
      answered_silently = true;  // e.g. NMT stopped: no COMMAND, so the SYNC's stamp
    }
  };
  // The latest time the live joint can have handled the latest SYNC.
  auto joint_sync_ns = [&](int64_t* t) {
    if (answered_silently) {
      *t = sync_log_ns;
      return true;
    }
    if (!answer_known || answer_index >= recorded.cmd.size()) return false;  // not answered yet
    *t = std::max(sync_log_ns, recorded.cmd[answer_index].ts_ns - (answer_held ? deadline_ns : 0));
    return true;
  };

  const WalkResult w = walk(log_text, [&](const candump::Entry& e, std::string_view) {
    const CanFrame& f = e.frame;
    const int64_t ts = e.timestamp_ns();
    // A frame of the protocol in either format (classic, or CAN FD with BRS).
    const bool std_data = is_bus_frame(f, BusFormat::kClassic) || is_bus_frame(f, BusFormat::kFd);
    const bool mine_cmd = std_data && f.id == cmd_id, mine_emcy = std_data && f.id == em_id,
               mine_status = std_data && f.id == st_id;
    // What the live driver's clock did before this frame was on the bus.
    if (spec.model_driver && seen_sync && !timeout_reported && !m.cycle_pending()) {
      int64_t t_joint = 0;
      bool fire = joint_sync_ns(&t_joint) && ts - t_joint >= sync_timeout_ns;
      EmcyMsg em;
      if (!fire && mine_emcy && decode_emcy(f, node, &em, format_of(f)) == DecodeResult::kOk &&
          em.fault == FaultCode::kSyncLost && recorded.cmd.size() == produced.cmd.size() &&
          ts - sync_log_ns >= sync_timeout_ns - slack_ns) {
        fire = true;  // the live joint's own sync_lost, as late as its clock allows
      }
      if (fire) {
        m.hrt_on_sync_timeout();
        timeout_reported = true;
        ++res.driver_sync_timeouts;
      }
    }
    if (mine_cmd) {
      CommandMsg c;
      if (spec.model_driver && m.cycle_pending() && recorded.cmd.size() == produced.cmd.size() &&
          decode_command(f, node, &c, format_of(f)) == DecodeResult::kOk &&
          c.cycle == cycle_byte(m.sync_cycle())) {
        // The live joint answered this cycle before its sample, having
        // answered every earlier one: its sensor deadline fired.
        if (ts - sync_log_ns < deadline_ns - slack_ns) {
          ++res.driver_anomalies;
          std::snprintf(line, sizeof line,
                        "  cycle %u line %d: answered before its sample %.3f ms after the SYNC, "
                        "before the sensor deadline (%.3f ms)\n",
                        m.sync_cycle(), e.line, (ts - sync_log_ns) / 1e6, deadline_ns / 1e6);
          res.listing += line;
        }
        m.hrt_run_cycle();
        ++res.driver_held;
        answer_held = true;
        settle_answer();
      }
      recorded.cmd.push_back({f, log_cycle, e.line, ts});
      return;
    }
    if (mine_emcy) {
      recorded.emcy.push_back({f, log_cycle, e.line, ts});
      return;
    }
    if (mine_status) {
      if (is_drive_status(f, node)) recorded.status.push_back({f, log_cycle, e.line, ts});
      return;
    }
    const bool is_sync = std_data && f.id == wire::kSyncId;
    if (!(std_data && (f.id == wire::kNmtId || is_sync || f.id == sensor))) return;
    ++res.input_frames;
    if (is_sync) {
      SyncMsg s;
      if (decode_sync(f, &s, format_of(f)) == DecodeResult::kOk) log_cycle = s.counter;
    }
    const uint64_t syncs_before = m.counters().syncs;
    m.hrt_handle_frame(f);
    if (m.counters().syncs != syncs_before) {
      seen_sync = true;
      timeout_reported = false;
      sync_log_ns = ts;
      cmds_at_open = produced.cmd.size();  // a held close of the previous cycle is in already
      answer_known = answered_silently = answer_held = false;
    }
    if (m.cycle_ready()) m.hrt_run_cycle();
    settle_answer();
  });
  if (!w.ok) {
    res.ok = false;
    res.error = "line " + std::to_string(w.error.line) + ": " + w.error.message;
    return res;
  }
  // A recording that ends with the joint process stopping holds one more
  // COMMAND: the amplifier-off it sends on its way out. Model that exit.
  if (recorded.cmd.size() == produced.cmd.size() + 1) {
    CommandMsg last;
    if (decode_command(recorded.cmd.back().frame, node, &last,
                       format_of(recorded.cmd.back().frame)) == DecodeResult::kOk &&
        !last.torque_enable && last.motor_torque_nm == 0.0) {
      m.disable_amplifier();
    }
  }
  res.counters = m.counters();
  res.recorded = recorded.cmd.size();
  res.produced = produced.cmd.size();
  res.recorded_status = recorded.status.size();
  res.produced_status = produced.status.size();
  res.recorded_emcy = recorded.emcy.size();
  res.produced_emcy = produced.emcy.size();
  for (const Out& o : recorded.emcy) {
    EmcyMsg em;
    if (decode_emcy(o.frame, node, &em, format_of(o.frame)) == DecodeResult::kOk &&
        em.fault != FaultCode::kNone)
      ++res.recorded_fault_emcy;
  }
  if (!recorded.status.empty()) {
    StatusMsg s;
    if (decode_status(recorded.status.back().frame, node, &s,
                      format_of(recorded.status.back().frame)) == DecodeResult::kOk) {
      res.recorded_last_held = s.drive.missed_cycles;
      res.recorded_last_rejected = s.drive.rejected_frames;
    }
  }

  const size_t n = std::max(recorded.cmd.size(), produced.cmd.size());
  for (size_t k = 0; k < n; ++k) {
    const Out* r = k < recorded.cmd.size() ? &recorded.cmd[k] : nullptr;
    const Out* p = k < produced.cmd.size() ? &produced.cmd[k] : nullptr;
    if (r && p && same(r->frame, p->frame)) continue;
    ++res.differing;
    double dtau = std::nan("");
    if (r && p) {
      dtau = torque_of(p->frame, node) - torque_of(r->frame, node);
      if (std::isfinite(dtau)) res.max_abs_dtau_nm = std::max(res.max_abs_dtau_nm, std::fabs(dtau));
    }
    const uint32_t cycle = p ? p->cycle : r->cycle;
    if (res.first_diff_cycle < 0) {
      res.first_diff_cycle = cycle;
      res.first_diff_line = r ? r->line : 0;
    }
    if (static_cast<int>(res.differing) <= spec.max_listed) {
      const std::string rec = r ? candump::format_frame(r->frame) : "(none)";
      const std::string pro = p ? candump::format_frame(p->frame) : "(none)";
      std::snprintf(line, sizeof line,
                    "  #%zu cycle %u line %d: recorded %s, resim %s, dtau %+.5f Nm\n", k + 1, cycle,
                    r ? r->line : 0, rec.c_str(), pro.c_str(), dtau);
      res.listing += line;
    }
  }
  const size_t ne = std::max(recorded.emcy.size(), produced.emcy.size());
  for (size_t k = 0; k < ne; ++k) {
    const Out* r = k < recorded.emcy.size() ? &recorded.emcy[k] : nullptr;
    const Out* p = k < produced.emcy.size() ? &produced.emcy[k] : nullptr;
    if (r && p && same(r->frame, p->frame)) continue;
    if (static_cast<int>(++res.emcy_differing) <= spec.max_listed) {
      const std::string rec = r ? candump::format_frame(r->frame) : "(none)";
      const std::string pro = p ? candump::format_frame(p->frame) : "(none)";
      std::snprintf(line, sizeof line, "  EMCY #%zu cycle %u line %d: recorded %s, resim %s\n",
                    k + 1, p ? p->cycle : r->cycle, r ? r->line : 0, rec.c_str(), pro.c_str());
      res.listing += line;
    }
  }
  const size_t ns = std::max(recorded.status.size(), produced.status.size());
  for (size_t k = 0; k < ns; ++k) {
    const Out* r = k < recorded.status.size() ? &recorded.status[k] : nullptr;
    const Out* p = k < produced.status.size() ? &produced.status[k] : nullptr;
    if (r && p && same_status(*r, *p, node)) continue;
    if (static_cast<int>(++res.status_differing) <= spec.max_listed) {
      std::snprintf(line, sizeof line, "  STATUS #%zu cycle %u line %d: recorded %s, resim %s\n",
                    k + 1, p ? p->cycle : r->cycle, r ? r->line : 0, status_text(r, node).c_str(),
                    status_text(p, node).c_str());
      res.listing += line;
    }
  }
  return res;
}

}  // namespace mrm::trace
