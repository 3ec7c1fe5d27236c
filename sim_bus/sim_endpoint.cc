// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/sim_endpoint.h"

#include <cmath>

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
  return f;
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
  CommandMsg m;
  const DecodeResult r = decode_command(f, k.node, &m, fmt_);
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
