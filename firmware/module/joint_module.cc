// SPDX-License-Identifier: Apache-2.0
#include "firmware/module/joint_module.h"

#include <cmath>

#include "firmware/control/math.h"

namespace mrm::module {

JointModule::JointModule(const JointModuleConfig& cfg, CanPort* port) noexcept
    : cfg_(cfg),
      port_(port),
      slot_(cfg.control, cfg.kind),
      supervision_(static_cast<uint32_t>(cfg.safety.sensor_fault_cycles)),
      frozen_(static_cast<uint32_t>(cfg.safety.frozen_sensor_cycles)) {
  identification_.configure(cfg.identification, cfg.control, cfg.identification_turn,
                            cfg.identification_turns);
  contact_.configure(cfg.interaction, cfg.control);
  yield_.configure(cfg.interaction, cfg.control);
}

void JointModule::boot() noexcept {
  state_.boot();
  send_heartbeat();
  enter_preop();
}

void JointModule::enter_preop() noexcept {
  state_.enter_pre_operational();
  supervision_.on_pre_operational();
  start_pending_ = false;
  sensor_alive_.reset();
  frozen_.reset();
  send_heartbeat();
}

void JointModule::start_operation() noexcept {
  if (state_.faulted()) return;  // a latched fault needs a reset
  if (!have_sample_) {
    // The law starts from a measured angle: operation begins with the first
    // valid sample (an NMT start may overtake it on a loaded bus).
    start_pending_ = true;
    return;
  }
  start_pending_ = false;
  slot_.get().reset(sample_, cfg_.trajectory.evaluate(time_s()));
  contact_.reset();
  yield_.reset();
  contact_sent_active_ = false;
  contact_sent_class_ = interaction::ContactClass::kNone;
  contact_sent_episodes_ = 0;
  law_cycle_ = sync_cycle_;
  state_.start();
  send_heartbeat();
}

void JointModule::hrt_handle_frame(const CanFrame& f) noexcept {
  if (!is_bus_frame(f, cfg_.format)) {
    if (!(f.flags & CanFrame::kFlagError)) {
      ++counters_.rejected_frames;
      ++counters_.unknown_id;
    }
    return;
  }
  const FrameKind kind = classify(f.id);
  switch (kind.type) {
    case MessageType::kNmt: {
      NmtMsg m;
      if (decode_nmt(f, &m, cfg_.format) == DecodeResult::kOk) {
        if (nmt_addresses(m, cfg_.node)) on_nmt(m);
      } else {
        ++counters_.rejected_frames;
        ++counters_.bad_field;
      }
      return;
    }
    case MessageType::kSync: {
      SyncMsg m;
      if (decode_sync(f, &m, cfg_.format) == DecodeResult::kOk) {
        on_sync(m.counter);
      } else {
        ++counters_.rejected_frames;
        ++counters_.bad_length;
      }
      return;
    }
    case MessageType::kSensor:
      if (kind.node == cfg_.node) on_sensor(f);
      return;  // other joints' sensor frames are not ours (decentralized)
    case MessageType::kMotor:
      if (kind.node == cfg_.node) on_motor(f);
      return;
    case MessageType::kUnknown:
      ++counters_.rejected_frames;
      ++counters_.unknown_id;
      return;
    default:  // commands, status, EMCY, heartbeats of the bench: not for us, unless ours
      if (kind.node == cfg_.node) on_own_id_frame(f, kind.type);
      return;
  }
}

namespace {
// The frame decodes as `node`'s message of type M (CRC, length, fields).
template <typename M>
bool decodes(DecodeResult (*decode)(const CanFrame&, uint8_t, M*, BusFormat), const CanFrame& f,
             uint8_t node, BusFormat fmt) noexcept {
  M m;
  return decode(f, node, &m, fmt) == DecodeResult::kOk;
}
}  // namespace

void JointModule::on_own_id_frame(const CanFrame& f, MessageType type) noexcept {
  // Only a frame that decodes as this node's counts: a babbler's random
  // payload on our COMMAND id fails its CRC (and is the receiver's business).
  const uint8_t node = cfg_.node;
  const BusFormat fmt = cfg_.format;
  const bool valid = type == MessageType::kCommand   ? decodes(decode_command, f, node, fmt)
                     : type == MessageType::kStatus  ? decodes(decode_status, f, node, fmt)
                     : type == MessageType::kEmcy    ? decodes(decode_emcy, f, node, fmt)
                     : type == MessageType::kContact ? decodes(decode_contact, f, node, fmt)
                                                     : decodes(decode_heartbeat, f, node, fmt);
  if (!valid) return;
  ++counters_.foreign_frames;
  if (own_id_frames_ > 0 && sync_cycle_ - own_id_frame_cycle_ > kDuplicateGapCycles) {
    own_id_frames_ = 0;  // an old one: a replay or a forgery, long past
  }
  ++own_id_frames_;
  own_id_frame_cycle_ = sync_cycle_;
  if (own_id_frames_ >= kDuplicateFrames) enter_fault(FaultCode::kDuplicateNode, own_id_frames_);
}

void JointModule::on_nmt(const NmtMsg& m) noexcept {
  switch (m.command) {
    case NmtCommand::kStart:
      if (state_.may_start()) start_operation();
      break;
    case NmtCommand::kEnterIdentification:
      start_identification();  // refused outside pre-operational
      break;
    case NmtCommand::kStop:
      if (state_.stop()) send_heartbeat();
      break;
    case NmtCommand::kEnterPreOperational:
      if (!state_.faulted()) enter_preop();
      break;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      if (state_.faulted()) send_emcy(FaultCode::kNone, 0);  // CANopen "error reset"
      have_sync_counter_ = false;                            // a reset forgets the master's count
      // And its sample: operation restarts from a sample taken after the
      // reset, never from one before it (with it, an NMT start right after
      // the reset re-enabled the amplifier with the pre-fault command on a
      // held cycle: tests/fuzz fuzz_module).
      have_sample_ = false;
      own_id_frames_ = 0;
      state_.reset();
      send_heartbeat();
      enter_preop();
      break;
  }
}

void JointModule::on_sync(uint32_t cycle) noexcept {
  if (have_sync_counter_ && cycle == last_sync_counter_) {
    ++counters_.stale_syncs;  // a repeated SYNC: its cycle exists already
    return;
  }
  if (have_sync_counter_ && cycle < last_sync_counter_) {
    // The master restarted its count: the trajectory's time went back. A
    // joint in operation stops (first cause latched); then the new count
    // is followed, and the sensor board's alive sequence starts afresh.
    ++counters_.sync_restarts;
    if (state_.operational()) enter_fault(FaultCode::kSyncLost, 1);
    sensor_alive_.reset();
    motor_alive_.reset();
    have_sample_ = false;  // no velocity across the restart
  } else if (synced_ && cycle <= sync_cycle_) {
    // Real-time mode: the joint's clock opened this cycle already
    // (hrt_local_tick): the master's SYNC is late. Still open: this SYNC is its
    // SYNC and its sample may come (one run). Run already, on held data at
    // the joint's own deadline: the master's count wins and the cycle opens
    // again for its sample; the law steps once per cycle all the same (a
    // held run never steps it), and the master gets the answer it waits for.
    ++counters_.late_syncs;
    last_sync_counter_ = cycle;
    if (cycle == sync_cycle_ && !stepped_) return;
    // An older cycle than the one the joint's clock has open: that one's
    // period has not ended, so it is not run on held data here (a run now
    // counted a second held period inside one period of the joint's clock:
    // the supervision faulted at 4999 periods with N = 5000). It is
    // re-labelled as the master's cycle, and its period counts when it ends.
    stepped_ = true;
  }
  have_sync_counter_ = true;
  last_sync_counter_ = cycle;
  ++counters_.syncs;
  open_cycle(cycle);
}

void JointModule::hrt_local_tick() noexcept {
  if (!synced_) return;
  ++counters_.local_ticks;
  open_cycle(sync_cycle_ + 1);
}

void JointModule::open_cycle(uint32_t cycle) noexcept {
  // A cycle that never got a valid sample runs now, on held data.
  if (synced_ && !stepped_) hrt_run_cycle();
  synced_ = true;
  sync_cycle_ = cycle;
  fresh_ = false;
  stepped_ = false;
  supervision_.on_cycle_opened();
}

void JointModule::on_sensor(const CanFrame& f) noexcept {
  SensorMsg m;
  const DecodeResult r = decode_sensor(f, cfg_.node, &m, cfg_.format);
  if (r != DecodeResult::kOk) {
    ++counters_.rejected_frames;
    count_refused(r, &counters_.bad_crc, &counters_.bad_length, &counters_.bad_field);
    supervision_.on_invalid_frame();
    return;
  }
  if (refuses(sensor_alive_.check(m.alive))) {
    ++counters_.rejected_frames;
    ++counters_.stale;
    supervision_.on_invalid_frame();
    return;
  }
  if (!synced_ || m.cycle != cycle_byte(sync_cycle_) || stepped_) {
    ++counters_.late;  // valid but not for the cycle that is open
    // The open cycle's sample after the cycle ran held, and the joint has no
    // measured angle yet: it is one all the same. Without it, a first SENSOR
    // later than the sensor deadline left an NMT start pending until the next
    // cycle's sample, and a lock-step master sends the next SYNC only once
    // the node is operational (a 9 s start timeout, the arm halted: issue
    // 9's loaded campaign). Once the joint has a sample, a late one is only
    // counted: the law's data stay the cycles' own.
    if (synced_ && m.cycle == cycle_byte(sync_cycle_) && !have_sample_ && !m.encoder_fault &&
        !m.torque_sensor_fault) {
      take_sample(m);
      if (start_pending_ && state_.nmt() == NmtState::kPreOperational) start_operation();
    }
    return;
  }
  if (m.encoder_fault || m.torque_sensor_fault) {
    enter_fault(m.encoder_fault ? FaultCode::kEncoderFault : FaultCode::kTorqueSensorFault, 0);
    return;
  }
  // A reading that stopped changing under a live alive counter
  // (frozen_sensor_check.h): the sample is not used, like a flagged one.
  if (frozen_.on_sample(joint_torque_to_counts(m.joint_torque_nm)) && state_.may_latch()) {
    enter_fault(FaultCode::kSensorFrozen, frozen_.run());
    return;
  }
  take_sample(m);
  fresh_ = true;
  if (cfg_.auto_start && !auto_started_ && state_.nmt() == NmtState::kPreOperational) {
    auto_started_ = true;  // once: after a reset the joint waits for NMT start
    start_pending_ = true;
  }
  if (start_pending_ && state_.nmt() == NmtState::kPreOperational) start_operation();
}

void JointModule::take_sample(const SensorMsg& m) noexcept {
  // Velocity over the cycles since the last valid sample (held or lost cycles
  // in between must not read as a jump).
  const uint32_t cycles_since = have_sample_ ? sync_cycle_ - sample_cycle_ : 1;
  prev_q_ = have_sample_ ? sample_.q_rad : m.position_rad;
  sample_ = {m.position_rad, m.joint_torque_nm};
  if (have_motor_ && motor_cycle_ == sync_cycle_) {  // this cycle's motor encoder, if any
    sample_.theta_rad = motor_theta_;
    sample_.has_theta = true;
  }
  sample_cycle_ = sync_cycle_;
  velocity_ = (m.position_rad - prev_q_) /
              (cfg_.control.period_s * static_cast<double>(cycles_since == 0 ? 1 : cycles_since));
  have_sample_ = true;
}

// HARD-REAL-TIME.
void JointModule::hrt_run_cycle() noexcept {
  ++counters_.cycles;
  stepped_ = true;
  const SafetyParams& s = cfg_.safety;
  if (fresh_) {
    supervision_.on_fresh_cycle();
  } else {
    ++counters_.held_cycles;
    if (!supervise_by_period_) {  // lock-step: a held cycle is a period without a sample
      const FaultCode f = supervision_.on_held_period();
      if (f != FaultCode::kNone && state_.may_latch()) enter_fault(f, supervision_.streak());
    }
  }
  // Limits (on the last valid sample).
  active_limits_ = 0;
  if (have_sample_) {
    const double aq = std::fabs(sample_.q_rad), av = std::fabs(velocity_);
    if (aq > s.position_warn_rad) active_limits_ |= static_cast<uint8_t>(ActiveLimit::kPosition);
    if (av > s.velocity_warn_rad_s) active_limits_ |= static_cast<uint8_t>(ActiveLimit::kVelocity);
    if (state_.may_latch()) {
      if (aq > s.position_limit_rad)
        enter_fault(FaultCode::kPositionLimit, 0);
      else if (av > s.velocity_limit_rad_s)
        enter_fault(FaultCode::kVelocityLimit, 0);
    }
  }
  if (state_.faulted()) {
    // Damping needs a velocity from THIS cycle's valid sample: a held velocity
    // would be a constant push. It only ever replaces an enabled operation;
    // a joint that faulted before operation keeps its amplifier off.
    const bool damp = s.fallback_mode == FallbackMode::kDamping && fresh_ && state_.operational() &&
                      state_.fault() != FaultCode::kEncoderFault &&
                      state_.fault() != FaultCode::kDuplicateNode;  // two controllers: none drives
    state_.fault_output(damp);
    send_command(
        damp ? control::clip(-s.fallback_damping_nms_per_rad * velocity_, s.fallback_torque_cap_nm)
             : 0.0,
        damp);
  } else if (state_.identifying()) {
    if (fresh_)
      hrt_run_identification();
    else
      send_command(tau_sent_, true);  // held, as the law's
  } else if (state_.operational() && !fresh_) {
    // Below N: hold the last valid command. Stepping the law on a repeated
    // angle would read as a velocity dip, then a jump on the next sample.
    send_command(out_.tau_applied_nm, true);
  } else if (state_.operational()) {
    // The periods since the law last stepped that it never saw (held cycles,
    // lost SYNCs): it coasts over them, so the sample reads as what it is,
    // several periods after the last (docs/frame-loss.md). A gap beyond
    // kMaxCoastPeriods is coasted that far only (bounded time; the amplifier's
    // watchdog and the supervision act long before).
    const uint32_t gap = sync_cycle_ - law_cycle_;
    if (gap > 1) slot_.get().hrt_coast(gap - 1 < kMaxCoastPeriods ? gap - 1 : kMaxCoastPeriods);
    law_cycle_ = sync_cycle_;
    out_ = slot_.get().hrt_step(sample_, cfg_.trajectory.evaluate(time_s()));
    if (!out_.finite) {
      enter_fault(FaultCode::kNonFinite, 0);
      send_command(0.0, false);
    } else {
      hrt_interaction();
      if (out_.saturation_dir != 0) active_limits_ |= static_cast<uint8_t>(ActiveLimit::kTorque);
      send_command(out_.tau_applied_nm, true);
    }
  } else if (state_.nmt() == NmtState::kPreOperational) {
    send_command(0.0, false);  // answers the cycle: the amplifier stays off
  }
  if (++status_phase_ >= static_cast<uint32_t>(s.status_every_cycles)) {
    status_phase_ = 0;
    send_status();
    send_heartbeat();
  }
}

// HARD-REAL-TIME. Yielding off, the command is the law's, bit for bit.
void JointModule::hrt_interaction() noexcept {
  const interaction::ContactReport& c =
      contact_.hrt_step({sample_.tau_sensor_nm, out_.x3, out_.e, true}, sync_cycle_);
  // CONTACT is event driven: an onset, a change of class, an end.
  if (c.active != contact_sent_active_ || c.klass != contact_sent_class_ ||
      c.episodes != contact_sent_episodes_) {
    send_contact(c);
    contact_sent_active_ = c.active;
    contact_sent_class_ = c.klass;
    contact_sent_episodes_ = c.episodes;
  }
  if (!yield_.enabled()) return;
  const double tau = yield_.hrt_step(c, out_.tau_applied_nm, out_.e, out_.edot);
  if (tau == out_.tau_applied_nm) return;
  slot_.get().hrt_applied_instead(tau);  // the law's observer sees what really acted
  out_.tau_applied_nm = tau;
}

void JointModule::disable_amplifier() noexcept { send_command(0.0, false); }

// HARD-REAL-TIME.
void JointModule::hrt_supervise_period() noexcept {
  // Fresh runs (every run that was not held) since the last check, or a ready
  // cycle, which the loop runs next in this period (so that run is this
  // period's, not the next one's).
  const uint64_t fresh_runs = counters_.cycles - counters_.held_cycles;
  const bool ready = cycle_ready();
  const bool fresh = fresh_runs != fresh_runs_at_check_ || ready;
  fresh_runs_at_check_ = fresh_runs + (ready ? 1 : 0);
  if (fresh) return;  // the streak ended (or ends when the ready cycle runs)
  const FaultCode f = supervision_.on_held_period();
  if (f != FaultCode::kNone && state_.may_latch()) enter_fault(f, supervision_.streak());
}

// HARD-REAL-TIME.
void JointModule::hrt_on_missed_periods(uint32_t n) noexcept {
  counters_.missed_periods += n;
  if (n == 0 || !state_.may_latch()) return;
  const FaultCode f = supervision_.on_skipped_periods(n);
  if (f != FaultCode::kNone) enter_fault(f, supervision_.streak());
}

// HARD-REAL-TIME.
void JointModule::hrt_on_bus_state(CanBusState state) noexcept {
  const bool off = state == CanBusState::kBusOff;
  if (off == bus_off_) return;
  bus_off_ = off;
  if (off) {
    ++counters_.bus_off;
    if (state_.may_latch()) enter_fault(FaultCode::kBusOff, 0);
  } else if (state_.fault() == FaultCode::kBusOff) {
    send_emcy(FaultCode::kBusOff, 1);
  }
}

void JointModule::hrt_on_sync_timeout() noexcept {
  if (state_.may_latch()) enter_fault(FaultCode::kSyncLost, 0);
  // The amplifier must hear that the torque is off even without a cycle.
  send_command(0.0, false);
}

void JointModule::enter_fault(FaultCode code, uint32_t detail) noexcept {
  if (!state_.latch(code)) return;  // latched already: the first cause stays
  ++counters_.faults;
  send_emcy(code, detail);
  send_heartbeat();
}

void JointModule::hrt_set_timing(uint32_t wake_p99_us, uint32_t wake_max_us,
                                 uint32_t compute_max_us) noexcept {
  timing_ = {wake_p99_us, wake_max_us, compute_max_us};
}

}  // namespace mrm::module
