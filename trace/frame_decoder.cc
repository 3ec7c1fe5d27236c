// SPDX-License-Identifier: Apache-2.0
#include "trace/frame_decoder.h"

#include "firmware/interaction/contact_monitor.h"

#include <utility>

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace mrm::trace {

// Appends printf-style into a fixed buffer; a null buffer writes nothing, so
// --quiet pays for no formatting.
class FrameDecoder::Text {
 public:
  Text(char* buf, size_t cap) : p_(buf), end_(buf ? buf + cap : nullptr) {
    if (buf && cap) *buf = '\0';
  }
  bool on() const { return p_ != nullptr; }
  void add(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    if (!p_ || p_ + 1 >= end_) return;
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(p_, static_cast<size_t>(end_ - p_), fmt, ap);
    va_end(ap);
    if (n > 0) p_ = (p_ + n < end_) ? p_ + n : end_ - 1;
  }

 private:
  char* p_;
  char* end_;
};

FrameDecoder::FrameDecoder(const dbc::Database* db) : db_(db) {
  if (!db_) return;
  for (const dbc::Message& m : db_->messages) {
    if (!m.extended && m.id < by_id_.size()) by_id_[m.id] = &m;
  }
}

namespace {
void set_issue(FrameVerdict* v, FrameIssue i) {
  if (v->issue == FrameIssue::kNone) v->issue = i;
}
const char* onoff(bool b) { return b ? "1" : "0"; }
}  // namespace

bool FrameDecoder::agree(const dbc::Message& m, const char* signal, double codec_value,
                         const CanFrame& f, Text* t) {
  const dbc::Signal* s = m.signal(signal);
  if (!s) {
    t->add(" [DBC %s has no signal %s]", m.name.c_str(), signal);
    return false;
  }
  const auto raw = dbc::extract_raw(*s, f.data, f.len);
  if (!raw) {
    t->add(" [DBC %s.%s beyond the frame]", m.name.c_str(), signal);
    return false;
  }
  const double dbc_value = static_cast<double>(*raw) * s->factor + s->offset;
  // Both sides compute counts x LSB; allow for a factor written with fewer
  // digits in the DBC than in wire_format.h.
  const double tol = 1e-6 * std::fabs(s->factor) + 1e-9 * std::fabs(codec_value);
  if (std::fabs(dbc_value - codec_value) <= tol) return true;
  t->add(" [DBC %s.%s=%.9g, codec %.9g]", m.name.c_str(), signal, dbc_value, codec_value);
  return false;
}

void FrameDecoder::alive(AliveCounterCheck* check, uint8_t counter, FrameVerdict* v, Text* t) {
  switch (check->check(counter)) {
    case AliveResult::kFirst:
    case AliveResult::kOk:
      t->add(" alive=ok");
      break;
    case AliveResult::kOkLost:
      t->add(" alive=lost(%u)", check->lost());
      stats_.alive_lost_frames += check->lost();
      set_issue(v, FrameIssue::kAliveLost);
      break;
    case AliveResult::kRepeated:
      t->add(" alive=stale");
      ++stats_.alive_stale;
      set_issue(v, FrameIssue::kAliveStale);
      break;
    case AliveResult::kWrongSequence:
    case AliveResult::kInvalid:
      t->add(" alive=out-of-sequence");
      ++stats_.alive_sequence;
      set_issue(v, FrameIssue::kAliveSequence);
      break;
  }
}

FrameVerdict FrameDecoder::decode(const CanFrame& f, char* text, size_t cap) {
  Text t(text, cap);
  FrameVerdict v;
  ++stats_.frames;
  if (f.flags & CanFrame::kFlagError) {
    ++stats_.error_frames;
    v.issue = FrameIssue::kErrorFrame;
    t.add("ERROR FRAME class=0x%08X", static_cast<unsigned>(f.id));
    return v;
  }
  // Frames of the protocol come in either format (classic, or CAN FD with BRS).
  const bool foreign = !is_bus_frame(f, BusFormat::kClassic) && !is_bus_frame(f, BusFormat::kFd);
  v.kind = foreign ? FrameKind{} : classify(f.id);
  ++stats_.by_type[static_cast<int>(v.kind.type)];
  if (v.kind.type == MessageType::kUnknown) {
    ++stats_.unknown_id;
    v.issue = FrameIssue::kUnknownId;
    t.add("UNKNOWN id 0x%03X%s len %u", static_cast<unsigned>(f.id),
          (f.flags & CanFrame::kFlagExtended) ? " (29-bit)"
          : (f.flags & CanFrame::kFlagFd)     ? " (FD)"
          : (f.flags & CanFrame::kFlagRemote) ? " (remote)"
                                              : "",
          f.len);
    return v;
  }
  const uint8_t node = v.kind.node;
  DecodeResult r = DecodeResult::kOk;
  switch (v.kind.type) {
    case MessageType::kNmt: {
      NmtMsg m;
      r = decode_nmt(f, &m, format_of(f));
      t.add("NMT");
      if (r == DecodeResult::kOk) t.add(" command=%s node=%u", to_string(m.command), m.node);
      break;
    }
    case MessageType::kSync: {
      SyncMsg m;
      r = decode_sync(f, &m, format_of(f));
      t.add("SYNC");
      if (r == DecodeResult::kOk) t.add(" counter=%u", m.counter);
      break;
    }
    case MessageType::kSensor: {
      SensorMsg m;
      r = decode_sensor(f, node, &m, format_of(f));
      t.add("SENSOR j%u", node);
      if (r == DecodeResult::kOk) {
        t.add(
            " position=%.6f rad joint_torque=%.3f Nm cycle=%u enc_fault=%s tq_fault=%s amp_wd=%s "
            "crc=ok",
            m.position_rad, m.joint_torque_nm, m.cycle, onoff(m.encoder_fault),
            onoff(m.torque_sensor_fault), onoff(m.amp_watchdog));
        alive(&alive_sensor_[node], m.alive, &v, &t);
      }
      break;
    }
    case MessageType::kMotor: {
      MotorMsg m;
      r = decode_motor(f, node, &m, format_of(f));
      t.add("MOTOR j%u", node);
      if (r == DecodeResult::kOk) {
        t.add(" theta=%.6f rad cycle=%u crc=ok", m.theta_rad, m.cycle);
        alive(&alive_motor_[node], m.alive, &v, &t);
      }
      break;
    }
    case MessageType::kCommand: {
      CommandMsg m;
      r = decode_command(f, node, &m, format_of(f));
      t.add("COMMAND j%u", node);
      if (r == DecodeResult::kOk) {
        t.add(" motor_torque=%.5f Nm cycle=%u enable=%s crc=ok", m.motor_torque_nm, m.cycle,
              onoff(m.torque_enable));
        alive(&alive_command_[node], m.alive, &v, &t);
      }
      break;
    }
    case MessageType::kStatus: {
      StatusMsg m;
      r = decode_status(f, node, &m, format_of(f));
      t.add("STATUS j%u", node);
      if (r == DecodeResult::kOk) {
        if (m.page == StatusPage::kDrive) {
          t.add(" page=drive state=%s fault=%s limits=0x%X missed=%u rejected=%u crc=ok",
                to_string(m.drive.state), to_string(m.drive.fault), m.drive.active_limits,
                m.drive.missed_cycles, m.drive.rejected_frames);
        } else {
          t.add(" page=timing wake_p99=%u us wake_max=%u us compute_max=%u us crc=ok",
                m.timing.wake_latency_p99_us, m.timing.wake_latency_max_us,
                m.timing.compute_max_us);
        }
        alive(&alive_status_[node], m.alive, &v, &t);
      }
      break;
    }
    case MessageType::kEmcy: {
      EmcyMsg m;
      r = decode_emcy(f, node, &m, format_of(f));
      t.add("EMCY j%u", node);
      if (r == DecodeResult::kOk) {
        t.add(" code=0x%04X (%s) register=0x%02X fault=%s cycle=%u detail=%u", m.error_code,
              to_string(static_cast<EmcyCode>(m.error_code)), m.error_register, to_string(m.fault),
              m.cycle, m.detail);
      }
      break;
    }
    case MessageType::kContact: {
      ContactMsg m;
      r = decode_contact(f, node, &m, format_of(f));
      t.add("CONTACT j%u", node);
      if (r == DecodeResult::kOk) {
        t.add(" class=%s %s episode=%u peak=%.2f Nm duration=%u cycles pulses=%u crc=ok",
              to_string(static_cast<interaction::ContactClass>(m.klass)),
              m.active ? "open" : "ended", m.episode, m.peak_torque_nm, m.duration_cycles,
              m.pulses);
        alive(&alive_contact_[node], m.alive, &v, &t);
      }
      break;
    }
    case MessageType::kHeartbeat: {
      HeartbeatMsg m;
      r = decode_heartbeat(f, node, &m, format_of(f));
      t.add("HEARTBEAT j%u", node);
      if (r == DecodeResult::kOk) t.add(" state=%s", to_string(m.state));
      break;
    }
    case MessageType::kUnknown:
      break;
  }
  switch (r) {
    case DecodeResult::kOk:
      break;
    case DecodeResult::kWrongLength:
      ++stats_.wrong_length;
      set_issue(&v, FrameIssue::kWrongLength);
      t.add(" WRONG LENGTH %u", f.len);
      break;
    case DecodeResult::kBadCrc:
      ++stats_.bad_crc;
      set_issue(&v, FrameIssue::kBadCrc);
      t.add(" crc=BAD");
      break;
    default:
      ++stats_.bad_field;
      set_issue(&v, FrameIssue::kBadField);
      t.add(" INVALID (%s)", to_string(r));
      break;
  }
  if (r == DecodeResult::kOk) check_dbc(f, &v, &t);
  if (v.issue != FrameIssue::kNone && v.issue != FrameIssue::kDbcMismatch) {
    t.add("  <-- %s", to_string(v.issue));
  }
  return v;
}

// Re-decodes the (codec-valid) frame through the DBC and compares every signal
// the codec knows. Decoded again here rather than kept from above so that the
// switch stays one readable place per message.
void FrameDecoder::check_dbc(const CanFrame& f, FrameVerdict* v, Text* t) {
  if (!db_) return;
  const dbc::Message* m = by_id_[f.id];
  bool ok = true;
  if (!m) {
    t->add(" [DBC has no message 0x%03X]", static_cast<unsigned>(f.id));
    ok = false;
  } else if (m->dlc != f.len) {
    t->add(" [DBC %s DLC %u]", m->name.c_str(), m->dlc);
    ok = false;
  } else {
    const uint8_t node = classify(f.id).node;
    auto a = [&](const char* s, double value) { ok = agree(*m, s, value, f, t) && ok; };
    switch (classify(f.id).type) {
      case MessageType::kNmt: {
        NmtMsg x;
        decode_nmt(f, &x, format_of(f));
        a("Command", static_cast<double>(x.command));
        a("Node", x.node);
        break;
      }
      case MessageType::kSync: {
        SyncMsg x;
        decode_sync(f, &x, format_of(f));
        a("Counter", x.counter);
        break;
      }
      case MessageType::kSensor: {
        SensorMsg x;
        decode_sensor(f, node, &x, format_of(f));
        a("Position", x.position_rad);
        a("JointTorque", x.joint_torque_nm);
        a("Cycle", x.cycle);
        a("AliveCounter", x.alive);
        a("EncoderFault", x.encoder_fault);
        a("TorqueSensorFault", x.torque_sensor_fault);
        a("AmpWatchdog", x.amp_watchdog);
        a("Crc", f.data[7]);
        break;
      }
      case MessageType::kMotor: {  // the motor encoder (MOTOR): angle, cycle, E2E
        MotorMsg x;
        if (decode_motor(f, node, &x, format_of(f)) == DecodeResult::kOk) {
          for (const auto& [s, value] :
               {std::pair<const char*, double>{"MotorPosition", x.theta_rad},
                {"Cycle", x.cycle},
                {"AliveCounter", x.alive},
                {"Crc", f.data[5]}}) {
            a(s, value);
          }
        }
        break;
      }
      case MessageType::kCommand: {
        CommandMsg x;
        decode_command(f, node, &x, format_of(f));
        a("MotorTorque", x.motor_torque_nm);
        a("Cycle", x.cycle);
        a("AliveCounter", x.alive);
        a("TorqueEnable", x.torque_enable);
        a("Crc", f.data[4]);
        break;
      }
      case MessageType::kStatus: {
        StatusMsg x;
        decode_status(f, node, &x, format_of(f));
        a("Page", static_cast<double>(x.page));
        a("AliveCounter", x.alive);
        if (x.page == StatusPage::kDrive) {
          a("DriveState", static_cast<double>(x.drive.state));
          a("FaultCode", static_cast<double>(x.drive.fault));
          a("TorqueLimitActive", (x.drive.active_limits >> 0) & 1);
          a("VelocityLimitActive", (x.drive.active_limits >> 1) & 1);
          a("PositionLimitActive", (x.drive.active_limits >> 2) & 1);
          a("MissedCycles", x.drive.missed_cycles);
          a("RejectedFrames", x.drive.rejected_frames);
        } else {
          a("WakeLatencyP99", x.timing.wake_latency_p99_us);
          a("WakeLatencyMax", x.timing.wake_latency_max_us);
          a("ComputeMax", x.timing.compute_max_us);
        }
        break;
      }
      case MessageType::kContact: {
        ContactMsg x;
        if (decode_contact(f, node, &x, format_of(f)) == DecodeResult::kOk) {
          for (const auto& [s, value] : {std::pair<const char*, double>{"Class", x.klass},
                                         {"Active", x.active},
                                         {"Episode", x.episode},
                                         {"PeakTorque", x.peak_torque_nm},
                                         {"Duration", x.duration_cycles},
                                         {"AliveCounter", x.alive},
                                         {"Pulses", x.pulses},
                                         {"Crc", f.data[7]}}) {
            a(s, value);
          }
        }
        break;
      }
      case MessageType::kEmcy: {
        EmcyMsg x;
        decode_emcy(f, node, &x, format_of(f));
        a("ErrorCode", x.error_code);
        a("ErrorRegister", x.error_register);
        a("FaultCode", static_cast<double>(x.fault));
        a("Cycle", x.cycle);
        a("Detail", x.detail);
        break;
      }
      case MessageType::kHeartbeat: {
        HeartbeatMsg x;
        decode_heartbeat(f, node, &x, format_of(f));
        a("NmtState", static_cast<double>(x.state));
        break;
      }
      case MessageType::kUnknown:
        break;
    }
  }
  v->dbc_checked = true;
  if (!ok) {
    ++stats_.dbc_mismatch;
    set_issue(v, FrameIssue::kDbcMismatch);
    t->add("  <-- DBC disagrees");
  } else {
    t->add(" dbc=ok");
  }
}

}  // namespace mrm::trace
