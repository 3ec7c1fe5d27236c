// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/sim_endpoint.h"

#include <cmath>

#include "firmware/auth/session.h"
#include "firmware/protocol/quantize.h"
#include "firmware/protocol/wire_format.h"

namespace mrm::sim {

SimEndpoint::SimEndpoint(int joints, uint32_t watchdog_cycles, BusFormat fmt)
    : n_(joints), watchdog_(watchdog_cycles), fmt_(fmt) {}

CanFrame SimEndpoint::hrt_sync_frame(uint32_t cycle) noexcept {
  cycle_ = cycle;
  for (int i = 0; i < n_; ++i) got_[i] = false;
  CanFrame f;
  encode_sync(SyncMsg{cycle}, &f, fmt_);
  if (auth_) auth::hrt_protect(&f, master_key_, {epoch_, cycle});
  return f;
}

bool SimEndpoint::enable_auth(const uint8_t (*keys)[auth::kKeyBytes], const uint8_t* master,
                              uint32_t epoch) noexcept {
  uint8_t k[auth::kKeyBytes];
  for (size_t b = 0; b < auth::kKeyBytes; ++b) k[b] = master[b];
  bool ok = master_key_.set_key(k);
  for (int i = 0; i < n_ && ok; ++i) ok = joint_key_[i].set_key(keys[i]);
  auth_ = ok;
  epoch_ = epoch;
  return ok;
}

bool SimEndpoint::hrt_take_sync(const CanFrame& f, SyncMsg* out) noexcept {
  if (!auth_) return decode_sync(f, out, fmt_) == DecodeResult::kOk;
  auth::Freshness fv;
  CanFrame plain;
  if (!auth::carried_freshness(f, &fv) || fv.epoch < epoch_ ||
      (fv.epoch == epoch_ && have_sync_ && fv.counter <= last_sync_) ||
      auth::hrt_verify(f, master_key_, fv, &plain) != auth::AuthResult::kOk ||
      decode_sync(plain, out, fmt_) != DecodeResult::kOk) {
    ++c_.auth_failed;
    return false;
  }
  epoch_ = fv.epoch;  // the master's next boot: its epoch signs this side's frames too
  have_sync_ = true;
  last_sync_ = fv.counter;
  return true;
}

bool SimEndpoint::hrt_sign_nmt(CanFrame* f) noexcept {
  if (!auth_ || f->len <= wire::kNmtNodeByte) return false;
  const uint8_t node = f->data[wire::kNmtNodeByte];
  if (node > n_) return false;
  return auth::hrt_protect(f, node == 0 ? master_key_ : joint_key_[node - 1],
                           {epoch_, ++nmt_sequence_});
}

bool SimEndpoint::hrt_sensor_frame(int i, uint32_t cycle, double position_rad, double torque_nm,
                                   CanFrame* out) noexcept {
  SensorMsg m;
  m.position_rad = position_rad;
  m.joint_torque_nm = torque_nm;
  m.cycle = cycle_byte(cycle);
  const bool injecting = inject_.joint == i + 1 && cycle >= inject_.from_cycle &&
                         cycle < inject_.from_cycle + inject_.cycles;
  if (injecting && inject_.kind == SensorFaultInjection::kDrop) return false;
  if (injecting && inject_.kind == SensorFaultInjection::kFrozen) {
    m.position_rad = last_position_[i];
    m.joint_torque_nm = last_torque_[i];
  }
  last_position_[i] = m.position_rad;
  last_torque_[i] = m.joint_torque_nm;
  if (injecting && inject_.kind == SensorFaultInjection::kPayload)
    m.position_rad += SensorFaultInjection::kPayloadStep_rad;
  // A stale counter repeats the last value sent instead of advancing.
  if (injecting && inject_.kind == SensorFaultInjection::kStaleCounter) {
    m.alive = last_alive_[i];
  } else {
    m.alive = last_alive_[i] = sensor_alive_[i].next();
  }
  encode_sensor(static_cast<uint8_t>(i + 1), m, out, fmt_);
  if (injecting && inject_.kind == SensorFaultInjection::kBadCrc)
    out->data[wire::kSensorCrcByte] ^= 0x5A;
  if (auth_) auth::hrt_protect(out, joint_key_[i], {epoch_, cycle});
  return true;
}

void SimEndpoint::hrt_motor_frame(int i, uint32_t cycle, double theta_rad, CanFrame* out) noexcept {
  MotorMsg m;
  m.theta_rad = theta_rad;
  m.cycle = cycle_byte(cycle);
  m.alive = motor_alive_[i].next();
  encode_motor(static_cast<uint8_t>(i + 1), m, out, fmt_);
}

void SimEndpoint::hrt_on_frame(const CanFrame& f) noexcept {
  const FrameKind k = classify(f.id);
  if (f.flags & CanFrame::kFlagError) return;
  if (k.type == MessageType::kUnknown || !is_bus_frame(f, fmt_)) {
    ++c_.rejected;
    ++c_.unknown_id;
    return;
  }
  if (k.type == MessageType::kEmcy && k.node >= 1 && k.node <= n_) {
    EmcyMsg e;
    if (decode_emcy(f, k.node, &e, fmt_) == DecodeResult::kOk)
      faulted_[k.node - 1] = e.fault != FaultCode::kNone;
    return;
  }
  if (k.type != MessageType::kCommand) return;
  if (k.node < 1 || k.node > n_) {
    ++c_.rejected;
    ++c_.unknown_id;
    return;
  }
  const int i = k.node - 1;
  CanFrame plain = f;
  if (auth_) {
    uint8_t cyc = 0;
    if (!auth::cycle_byte_of(f, &cyc) ||
        auth::hrt_verify(f, joint_key_[i], {epoch_, auth::counter_for_cycle_byte(cycle_, cyc)},
                         &plain) != auth::AuthResult::kOk) {
      ++c_.auth_failed;  // a forgery, a replay, or another key: never applied
      return;
    }
  }
  CommandMsg m;
  const DecodeResult r = decode_command(plain, k.node, &m, fmt_);
  if (r != DecodeResult::kOk) {
    ++c_.rejected;
    count_refused(r, &c_.bad_crc, &c_.bad_length, &c_.bad_field);
    return;
  }
  if (inject_.kind == SensorFaultInjection::kCommandPayload && inject_.joint == k.node &&
      cycle_ >= inject_.from_cycle && cycle_ < inject_.from_cycle + inject_.cycles &&
      m.cycle == cycle_byte(cycle_)) {
    // The frame's int16 torque field (little endian), one bit flipped.
    const auto raw = static_cast<uint16_t>(f.data[wire::kCommandTorqueByte] |
                                           (f.data[wire::kCommandTorqueByte + 1] << 8));
    const auto flipped = static_cast<int16_t>(raw ^ (1u << SensorFaultInjection::kCommandBit));
    m.motor_torque_nm = flipped * wire::kMotorTorqueLsbNm;
  }
  // Two controllers on one joint (a duplicate node id): a second valid
  // command for the cycle that is not the same frame again (a bus duplicate,
  // a replay: the alive check's business) refuses the joint's cycle.
  const CommandMsg& t = taken_[i];
  if (got_[i] && m.cycle == cycle_byte(cycle_) &&
      (m.alive != t.alive || m.motor_torque_nm != t.motor_torque_nm ||
       m.torque_enable != t.torque_enable)) {
    if (!doubled_[i]) ++c_.doubled;
    doubled_[i] = true;
    return;
  }
  if (refuses(command_alive_[i].check(m.alive))) {
    ++c_.rejected;
    ++c_.stale;
    return;
  }
  if (m.cycle != cycle_byte(cycle_) || got_[i]) {
    ++c_.late;
    return;
  }
  if (!hrt_plausible(i, m)) {
    ++c_.implausible;
    return;
  }
  got_[i] = true;
  taken_[i] = m;
  ++c_.commands_ok;
  tau_[i] = m.motor_torque_nm;
  enabled_[i] = m.torque_enable;
}

bool SimEndpoint::hrt_plausible(int i, const CommandMsg& m) noexcept {
  const double limit = limit_[i];
  if (limit <= 0.0 || !m.torque_enable) return true;  // torque off is always plausible
  if (faulted_[i]) return false;
  return std::fabs(m.motor_torque_nm) <= limit + wire::kMotorTorqueLsbNm;
}

bool SimEndpoint::hrt_all_commands() const noexcept {
  for (int i = 0; i < n_; ++i) {
    if (!got_[i]) return false;
  }
  return true;
}

void SimEndpoint::hrt_close_cycle(double* tau_nm) noexcept {
  for (int i = 0; i < n_; ++i) {
    if (got_[i]) {
      silent_[i] = 0;
      tripped_[i] = false;
    } else {
      ++c_.missed;
      if (++silent_[i] >= watchdog_ && !tripped_[i]) {
        tripped_[i] = true;
        ++c_.watchdog_trips;
      }
    }
    tau_nm[i] = (tripped_[i] || !enabled_[i] || doubled_[i]) ? 0.0 : tau_[i];
    doubled_[i] = false;
  }
}

}  // namespace mrm::sim
