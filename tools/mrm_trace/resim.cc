#include "tools/mrm_trace/resim.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "sim_bus/lockstep_runner.h"
#include "tools/mrm_trace/trace_input.h"

namespace mrm::trace {

namespace {

struct Cmd {
  CanFrame frame;
  uint32_t cycle = 0;  // SYNC counter it answers (the module's, or the log's last SYNC)
  int line = 0;
};

// Catches what the module sends; only its COMMAND frames matter here.
class CapturePort final : public CanPort {
 public:
  CapturePort(uint32_t command_id, std::vector<Cmd>* out) : id_(command_id), out_(out) {}
  void set_module(const module::JointModule* m) { m_ = m; }
  CanTxResult send(const CanFrame& f) noexcept override {
    if (f.id == id_ && !(f.flags & CanFrame::kFlagExtended))
      out_->push_back({f, m_->sync_cycle(), 0});
    return CanTxResult::kOk;
  }
  CanRxResult receive(RxFrame*, int64_t) noexcept override { return CanRxResult::kTimeout; }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }

 private:
  uint32_t id_;
  std::vector<Cmd>* out_;
  const module::JointModule* m_ = nullptr;
};

double torque_of(const CanFrame& f, uint8_t node) {
  CommandMsg m;
  if (decode_command(f, node, &m) != DecodeResult::kOk) return std::nan("");
  return m.torque_enable ? m.motor_torque_nm : 0.0;
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.len == b.len && a.flags == b.flags && std::memcmp(a.data, b.data, a.len) == 0;
}

}  // namespace

ResimResult resim(std::string_view log_text, const ResimSpec& spec) {
  ResimResult res;
  const uint8_t node = static_cast<uint8_t>(spec.joint);
  const uint32_t cmd_id = command_id(node), sensor = sensor_id(node);
  std::vector<Cmd> produced, recorded;
  CapturePort port(cmd_id, &produced);
  const module::JointModuleConfig cfg =
      sim::joint_module_config(*spec.bench, *spec.situation, spec.joint - 1, spec.controller);
  module::JointModule m(cfg, &port);
  port.set_module(&m);
  m.boot();
  const module::SafetyParams& safety = spec.bench->safety;
  const int64_t sync_timeout_ns = static_cast<int64_t>(safety.sync_timeout_s * 1e9);
  int64_t last_sync_ns = 0;
  bool seen_sync = false, timeout_reported = false;
  uint32_t log_cycle = 0;

  const WalkResult w = walk(log_text, [&](const candump::Entry& e, std::string_view) {
    const CanFrame& f = e.frame;
    const bool std_data = !(f.flags & (CanFrame::kFlagError | CanFrame::kFlagExtended |
                                       CanFrame::kFlagRemote | CanFrame::kFlagFd));
    // What the driver's clock did before this frame arrived.
    if (spec.model_driver && seen_sync && !timeout_reported &&
        e.timestamp_ns() - last_sync_ns >= sync_timeout_ns) {
      m.on_sync_timeout();
      timeout_reported = true;
    }
    if (std_data && f.id == cmd_id) {
      CommandMsg c;
      if (spec.model_driver && m.cycle_pending() &&
          decode_command(f, node, &c) == DecodeResult::kOk &&
          c.cycle == cycle_byte(m.sync_cycle())) {
        m.run_cycle();  // the live deadline fired before the sample came
      }
      recorded.push_back({f, log_cycle, e.line});
      return;
    }
    const bool is_sync = std_data && f.id == wire::kSyncId;
    if (!(std_data && (f.id == wire::kNmtId || is_sync || f.id == sensor))) return;
    ++res.input_frames;
    if (is_sync) {
      SyncMsg s;
      if (decode_sync(f, &s) == DecodeResult::kOk) log_cycle = s.counter;
    }
    m.handle_frame(f);
    if (is_sync) {
      last_sync_ns = e.timestamp_ns();
      seen_sync = true;
      timeout_reported = false;
    }
    if (m.cycle_ready()) m.run_cycle();
  });
  if (!w.ok) {
    res.ok = false;
    res.error = "line " + std::to_string(w.error.line) + ": " + w.error.message;
    return res;
  }
  // A recording that ends with the joint process stopping holds one more
  // COMMAND: the amplifier-off it sends on its way out. Model that exit.
  if (recorded.size() == produced.size() + 1) {
    CommandMsg last;
    if (decode_command(recorded.back().frame, node, &last) == DecodeResult::kOk &&
        !last.torque_enable && last.motor_torque_nm == 0.0) {
      m.disable_amplifier();
    }
  }
  res.recorded = recorded.size();
  res.produced = produced.size();
  const size_t n = std::max(recorded.size(), produced.size());
  char line[256];
  for (size_t k = 0; k < n; ++k) {
    const Cmd* r = k < recorded.size() ? &recorded[k] : nullptr;
    const Cmd* p = k < produced.size() ? &produced[k] : nullptr;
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
  return res;
}

}  // namespace mrm::trace
