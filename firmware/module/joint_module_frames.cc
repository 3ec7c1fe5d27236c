// SPDX-License-Identifier: Apache-2.0
// What the joint module puts on the bus: COMMAND, heartbeat, STATUS, EMCY.
#include "firmware/module/joint_module.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::module {

void JointModule::send(const CanFrame& f) noexcept {
  if (port_->hrt_send(f) != CanTxResult::kOk) ++counters_.tx_failures;
}

void JointModule::send_command(double tau_nm, bool enable) noexcept {
  CommandMsg m;
  m.motor_torque_nm = tau_nm;
  m.cycle = cycle_byte(sync_cycle_);
  m.alive = command_alive_.next();
  m.torque_enable = enable;
  CanFrame f;
  if (!written(encode_command(cfg_.node, m, &f, cfg_.format))) {
    // Only NaN/inf get here: never on the wire.
    enter_fault(FaultCode::kNonFinite, 1);
    return;
  }
  tau_sent_ = enable ? counts_to_motor_torque(motor_torque_to_counts(tau_nm)) : 0.0;
  ++counters_.commands_sent;
  send(f);
}

void JointModule::send_heartbeat() noexcept {
  CanFrame f;
  if (written(encode_heartbeat(cfg_.node, {state_.nmt()}, &f, cfg_.format))) send(f);
}

void JointModule::send_status() noexcept {
  StatusMsg m;
  m.page = status_page_ == 0 ? StatusPage::kDrive : StatusPage::kTiming;
  status_page_ = static_cast<uint8_t>((status_page_ + 1) % 2);
  m.alive = status_alive_.next();
  m.drive.state = state_.drive();
  m.drive.fault = state_.fault();
  m.drive.active_limits = active_limits_;
  m.drive.missed_cycles = static_cast<uint32_t>(counters_.held_cycles);
  m.drive.rejected_frames = static_cast<uint32_t>(counters_.rejected_frames);
  m.timing = timing_;
  CanFrame f;
  if (written(encode_status(cfg_.node, m, &f, cfg_.format))) send(f);
}

// The CONTACT frame's Class carries the monitor's classes by index.
static_assert(enum_names(interaction::ContactClass{}).count - 1 ==
                  static_cast<size_t>(wire::signal("CONTACT", "Class").max_raw),
              "CONTACT Class and interaction::ContactClass disagree");

void JointModule::send_contact(const interaction::ContactReport& c) noexcept {
  ContactMsg m;
  m.klass = static_cast<uint8_t>(c.klass);
  m.active = c.active;
  m.episode = static_cast<uint8_t>(c.episodes);
  m.peak_torque_nm = c.peak_nm;
  m.duration_cycles = c.duration_cycles;
  m.pulses = static_cast<uint8_t>(c.pulses > 255 ? 255 : c.pulses);
  m.alive = contact_alive_.next();
  CanFrame f;
  if (written(encode_contact(cfg_.node, m, &f, cfg_.format))) send(f);
}

void JointModule::send_emcy(FaultCode code, uint32_t detail) noexcept {
  EmcyMsg m;
  m.error_code = static_cast<uint16_t>(emcy_code_for(code));
  m.error_register = error_register_for(code);
  m.fault = code;
  m.cycle = cycle_byte(sync_cycle_);
  m.detail = detail;
  CanFrame f;
  if (written(encode_emcy(cfg_.node, m, &f, cfg_.format))) send(f);
}

}  // namespace mrm::module
