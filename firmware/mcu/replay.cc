// SPDX-License-Identifier: Apache-2.0
#include "firmware/mcu/replay.h"

#include <cstring>
#include <new>

#include "firmware/control/joint_params_check.h"
#include "firmware/protocol/wire_format.h"

namespace mrm::mcu {

namespace {

// Reads one frame of a stream at *pos; false at the end or on a bad record.
bool next_frame(const uint8_t* s, uint32_t size, uint32_t* pos, CanFrame* f) noexcept {
  if (*pos + 2 > size) return false;
  const uint8_t len = s[*pos] >> 4;
  if (len > 8 || *pos + 2 + len > size) return false;
  f->id = (static_cast<uint32_t>(s[*pos] & 0x07) << 8) | s[*pos + 1];
  f->len = len;
  f->flags = 0;
  std::memcpy(f->data, s + *pos + 2, len);
  *pos += 2 + len;
  return true;
}

// Holds what the module sends during one call; compared after the timed part.
class CapturePort final : public CanPort {
 public:
  static constexpr int kMax = 8;
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    if (n_ < kMax) sent_[n_] = f;
    ++n_;
    return CanTxResult::kOk;
  }
  CanRxResult hrt_receive(RxFrame*, int64_t) noexcept override { return CanRxResult::kTimeout; }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }
  int count() const noexcept { return n_; }
  const CanFrame& at(int i) const noexcept { return sent_[i]; }
  void clear() noexcept { n_ = 0; }

 private:
  CanFrame sent_[kMax];
  int n_ = 0;
};

alignas(module::JointModule) unsigned char g_module_storage[sizeof(module::JointModule)];
CapturePort g_port;

}  // namespace

ConfigError make_config(const ReplayConfig& c, module::JointModuleConfig* out,
                        control::ParamCheck* check) noexcept {
  size_t n = 0;
  const control::ParamInfo<control::JointControlParams>* ct =
      control::joint_control_param_table(&n);
  if (n != c.control_count) return ConfigError::kControlCount;
  for (size_t i = 0; i < n; ++i) ct[i].set(out->control, c.control[i]);
  const control::ParamInfo<module::SafetyParams>* st = module::safety_param_table(&n);
  if (n != c.safety_count) return ConfigError::kSafetyCount;
  for (size_t i = 0; i < n; ++i) st[i].set(out->safety, c.safety[i]);
  if (c.kind > static_cast<uint8_t>(control::ControllerKind::kBaselineSat))
    return ConfigError::kKind;
  out->kind = static_cast<control::ControllerKind>(c.kind);
  out->node = c.node;
  out->auto_start = c.auto_start;
  control::SineTerm terms[control::SineTrajectory::kMaxTerms];
  if (c.trajectory_terms > control::SineTrajectory::kMaxTerms) return ConfigError::kTrajectory;
  for (int i = 0; i < c.trajectory_terms; ++i) {
    terms[i] = {c.trajectory[3 * i], c.trajectory[3 * i + 1], c.trajectory[3 * i + 2]};
  }
  // Scale 1: the table holds the scaled amplitudes (x 1.0 keeps their bits).
  if (!out->trajectory.set(terms, c.trajectory_terms, 1.0)) return ConfigError::kTrajectory;
  *check = control::check_joint_control(out->control);
  return check->ok() ? ConfigError::kNone : ConfigError::kParams;
}

ReplayResult replay(const ReplayRun& run, const module::JointModuleConfig& cfg,
                    int32_t mutate_command, ReplayTiming* timing) noexcept {
  ReplayResult res;
  g_port.clear();
  module::JointModule* m = ::new (g_module_storage) module::JointModule(cfg, &g_port);
  const uint32_t cmd_id = command_id(cfg.node);
  uint32_t rec_pos = 0;
  bool rec_ok = true;
  // Compares what the last call sent with the next recorded COMMAND frames.
  auto compare_sent = [&] {
    for (int i = 0; i < g_port.count() && i < CapturePort::kMax; ++i) {
      const CanFrame& p = g_port.at(i);
      if (p.id != cmd_id || (p.flags & CanFrame::kFlagExtended)) continue;
      CanFrame r;
      const bool have = rec_ok && next_frame(run.commands, run.command_bytes, &rec_pos, &r);
      if (have && static_cast<int32_t>(res.recorded) == mutate_command && r.len > 0) r.data[0] ^= 1;
      if (have) ++res.recorded;
      const uint32_t index = res.produced++;
      if (have && r.id == p.id && r.len == p.len && p.flags == 0 &&
          std::memcmp(r.data, p.data, r.len) == 0)
        continue;
      if (res.differing++ == 0) {
        res.first_diff = static_cast<int32_t>(index);
        res.first_produced_len = p.len > 8 ? 8 : p.len;
        std::memcpy(res.first_produced, p.data, res.first_produced_len);
        res.first_recorded_len = have ? r.len : 0;
        if (have) std::memcpy(res.first_recorded, r.data, r.len);
      }
    }
    // One call sends a few frames (COMMAND, STATUS, heartbeat, EMCY): more
    // than kMax were not all compared, so the result cannot be trusted.
    if (g_port.count() > CapturePort::kMax) res.well_formed = false;
    g_port.clear();
  };
  uint32_t cycle_acc = 0;
  bool in_cycle = false;
  auto close_cycle = [&] {
    if (timing && timing->ticks && in_cycle && timing->cycles < timing->capacity)
      timing->cycle_ticks[timing->cycles++] = cycle_acc;
    cycle_acc = 0;
  };
  m->boot();
  compare_sent();
  const uint32_t sensor = sensor_id(cfg.node);
  uint32_t pos = 0;
  CanFrame f;
  while (pos < run.input_bytes) {
    if (!next_frame(run.inputs, run.input_bytes, &pos, &f) ||
        !(f.id == wire::kNmtId || f.id == wire::kSyncId || f.id == sensor)) {
      res.well_formed = false;
      break;
    }
    ++res.inputs;
    if (f.id == wire::kSyncId) {
      close_cycle();
      in_cycle = true;
    }
    const uint32_t t0 = (timing && timing->ticks) ? timing->ticks() : 0;
    m->hrt_handle_frame(f);
    if (m->cycle_ready()) m->hrt_run_cycle();
    if (timing && timing->ticks) cycle_acc += timing->ticks() - t0;
    compare_sent();
  }
  close_cycle();
  // Recorded frames the module never produced.
  CanFrame r;
  while (rec_ok && rec_pos < run.command_bytes) {
    if (!next_frame(run.commands, run.command_bytes, &rec_pos, &r)) {
      res.well_formed = false;
      break;
    }
    const uint32_t index = res.recorded++;
    if (res.differing++ == 0) res.first_diff = static_cast<int32_t>(index);
  }
  res.held_cycles = static_cast<uint32_t>(m->counters().held_cycles);
  res.rejected_frames = static_cast<uint32_t>(m->counters().rejected_frames);
  res.faults = static_cast<uint32_t>(m->counters().faults);
  m->~JointModule();
  return res;
}

}  // namespace mrm::mcu
