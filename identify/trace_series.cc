// SPDX-License-Identifier: Apache-2.0
#include "identify/trace_series.h"

#include "trace/trace_input.h"

namespace mrm::identify {

namespace {

void note_fault(JointSeries* j, FaultCode f, uint64_t cycle) {
  if (f == FaultCode::kNone || j->fault != FaultCode::kNone) return;
  j->fault = f;
  j->fault_cycle = cycle;
}

void grow(JointSeries* j, uint64_t cycles) {
  j->q.resize(cycles, 0.0);
  j->tau_s.resize(cycles, 0.0);
  j->tau.resize(cycles, 0.0);
  j->have_sensor.resize(cycles, 0);
  j->have_command.resize(cycles, 0);
  j->enabled.resize(cycles, 0);
}

}  // namespace

TraceSeries read_series(std::string_view log_text, int joints, double period_s) {
  TraceSeries out;
  out.period_s = period_s;
  out.joints.assign(static_cast<size_t>(joints), {});
  bool have_sync = false;
  uint32_t first = 0, counter = 0;
  uint64_t index = 0;
  const trace::WalkResult w = trace::walk(log_text, [&](const candump::Entry& e, std::string_view) {
    const CanFrame& f = e.frame;
    if (f.flags & (CanFrame::kFlagError | CanFrame::kFlagExtended | CanFrame::kFlagRemote)) return;
    const FrameKind k = classify(f.id);
    const BusFormat fmt = format_of(f);
    if (k.type == MessageType::kSync) {
      SyncMsg s;
      if (decode_sync(f, &s, fmt) != DecodeResult::kOk) return;
      if (!have_sync) first = s.counter;
      have_sync = true;
      counter = s.counter;
      index = static_cast<uint32_t>(counter - first);
      if (index + 1 > out.cycles) {
        out.cycles = index + 1;
        for (JointSeries& j : out.joints) grow(&j, out.cycles);
      }
      return;
    }
    if (!have_sync || k.node < 1 || k.node > joints) return;
    JointSeries& j = out.joints[k.node - 1];
    switch (k.type) {
      case MessageType::kSensor: {
        SensorMsg s;
        if (decode_sensor(f, k.node, &s, fmt) != DecodeResult::kOk) return;
        if (s.cycle != cycle_byte(counter) || j.have_sensor[index]) return;
        j.have_sensor[index] = 1;
        j.q[index] = s.position_rad;
        j.tau_s[index] = s.joint_torque_nm;
        return;
      }
      case MessageType::kCommand: {
        CommandMsg c;
        if (decode_command(f, k.node, &c, fmt) != DecodeResult::kOk) return;
        if (c.cycle != cycle_byte(counter) || j.have_command[index]) return;
        j.have_command[index] = 1;
        j.tau[index] = c.torque_enable ? c.motor_torque_nm : 0.0;
        j.enabled[index] = c.torque_enable ? 1 : 0;
        return;
      }
      case MessageType::kStatus: {
        StatusMsg s;
        if (decode_status(f, k.node, &s, fmt) != DecodeResult::kOk) return;
        if (s.page != StatusPage::kDrive) return;
        if (s.drive.state == DriveState::kIdentification) ++j.identification_status;
        note_fault(&j, s.drive.fault, index);
        return;
      }
      case MessageType::kEmcy: {
        EmcyMsg m;
        if (decode_emcy(f, k.node, &m, fmt) != DecodeResult::kOk) return;
        note_fault(&j, m.fault, index);
        return;
      }
      default:
        return;
    }
  });
  if (!w.ok) {
    out.ok = false;
    out.error = "line " + std::to_string(w.error.line) + ": " + w.error.message;
  } else if (!have_sync) {
    out.ok = false;
    out.error = "no SYNC frame: not a trace of the joint bus";
  }
  return out;
}

}  // namespace mrm::identify
