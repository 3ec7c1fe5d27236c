// SPDX-License-Identifier: Apache-2.0
// One joint module's firmware: NMT / drive state machine
// (drive_state_machine.h), sensor-frame supervision (E2E, freshness:
// sensor_supervision.h; limits), the control law, and the frames it
// owes the bus (command every cycle, STATUS and heartbeat periodically, EMCY
// on a fault). It knows nothing of Linux: frames go out through a CanPort and
// come in through hrt_handle_frame(); mrm-joint (tools/) drives it from SocketCAN,
// the in-process runner (sim_bus/) drives it directly, one day an MCU's CAN
// interrupt will. Decentralized: it reads only its own joint's frames.
//
// Cycle: SYNC(k) starts cycle k; the first valid SENSOR frame answering k
// makes cycle_ready(); hrt_run_cycle() steps the law and sends COMMAND(k). A cycle
// without a valid sample holds the last valid data and counts; N such cycles in
// a row latch a fault (zero torque or damping), send an EMCY, and only an NMT
// reset-node clears it. A cycle runs once: a SYNC whose counter is not after
// the last one opens nothing (a repeat is ignored; a counter that went back
// means the master restarted: fault when operational, then the new count is
// followed). In real-time mode a late SYNC of a cycle the joint opened on its
// own clock (hrt_local_tick) is counted (late_syncs): still open, it is that
// cycle's SYNC; already run on held data, the master's count wins and the
// cycle opens again for its sample. The law steps at most once per cycle
// index either way: a held run never steps it.
//
// Duplicate node id: the joint never hears its own frames (a CAN controller,
// or a SocketCAN socket without CAN_RAW_RECV_OWN_MSGS, does not receive what
// it sent), so a valid frame on one of its own transmit ids (COMMAND, STATUS,
// EMCY, heartbeat) is another node's with the same id. kDuplicateFrames of
// them, each within kDuplicateGapCycles of the last, latch kDuplicateNode in
// any state (EMCY 0x8150, CAN-ID collision): the amplifier stays or goes off,
// and a joint that faulted before operation is never started. Both nodes of
// the pair see each other's COMMAND (sent every cycle, also pre-operational):
// the fault latches within kDuplicateFrames cycles of both running, or of
// kDuplicateFrames heartbeats before any SYNC. A single replayed or forged
// frame (tests/hil/bus_inject.sh) is counted, not a fault, and so is a
// COMMAND that answers no SYNC the joint has open (a babbler's, valid by
// chance).
//
// Drive state (CiA 402): a latched fault is kFaultReaction while the damping
// fallback acts (amplifier on, damping torque), kFault while the torque is off.
//
// HARD-REAL-TIME: hrt_handle_frame(), hrt_run_cycle(), hrt_on_sync_timeout(): no heap, no
// locks, no exceptions, no I/O but the CanPort.
#pragma once

#include <cstdint>

#include "firmware/auth/session.h"
#include "firmware/control/controller_slot.h"
#include "firmware/control/trajectory.h"
#include "firmware/interaction/contact_monitor.h"
#include "firmware/interaction/yield_policy.h"
#include "firmware/module/drive_state_machine.h"
#include "firmware/module/frozen_sensor_check.h"
#include "firmware/module/identification_mode.h"
#include "firmware/module/module_counters.h"
#include "firmware/module/safety_params.h"
#include "firmware/module/sensor_supervision.h"
#include "firmware/ports/can_port.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/quantize.h"

namespace mrm::module {

struct JointModuleConfig {
  uint8_t node = 1;
  control::JointControlParams control;
  control::ControllerKind kind = control::ControllerKind::kAdrc;
  control::SineTrajectory trajectory;
  SafetyParams safety;
  bool auto_start = false;  // go operational without waiting for NMT start
  wire::BusFormat format = wire::BusFormat::kClassic;  // the bench's bus (classic / FD with BRS)
  // Identification mode (identification_mode.h): its limits, and this joint's
  // turn (0-based) among the arm's joints in the shared excitation plan.
  IdentificationParams identification;
  uint8_t identification_turn = 0, identification_turns = 1;
  // Authenticated bus (firmware/auth/session.h; CAN FD only): NMT, SYNC and
  // SENSOR are checked, COMMAND and EMCY signed. Without valid keys
  // (keys_valid false) nothing verifies: the joint never syncs nor starts.
  bool authenticate = false;
  bool keys_valid = false;
  auth::Keys keys;
  uint32_t min_epoch = 0;  // the lowest master epoch taken (the last boot's, if kept)
  // The contact monitor's and the yielding policy's settings (yielding off by default).
  interaction::InteractionParams interaction;
};

class JointModule {
 public:
  JointModule(const JointModuleConfig& cfg, CanPort* port) noexcept;

  // Boot: heartbeat boot-up, then pre-operational (reads sensors, no torque).
  void boot() noexcept;
  // HARD-REAL-TIME. Every received frame goes here.
  void hrt_handle_frame(const CanFrame& f) noexcept;
  // A valid sample for the current SYNC cycle is waiting and the cycle has not run.
  bool cycle_ready() const noexcept { return synced_ && fresh_ && !stepped_; }
  // The current cycle has not run yet (the driver may run it on held data).
  bool cycle_pending() const noexcept { return synced_ && !stepped_; }
  // HARD-REAL-TIME. Runs the current cycle (fresh sample, or held data).
  void hrt_run_cycle() noexcept;
  // HARD-REAL-TIME (one store; the loop calls it as it starts). Real-time
  // mode (runtime/realtime_loop): the sensor supervision counts periods of the
  // joint's own clock (hrt_supervise_period() once a period), not cycles run
  // on held data, because a SYNC's cycle can stay open into the next period.
  // Lock-step mode keeps one count per held cycle: there a cycle is a period.
  void hrt_supervise_by_period() noexcept { supervise_by_period_ = true; }
  // HARD-REAL-TIME. Real-time mode: once a period, before the period's cycle
  // runs. A period in which no fresh valid sample came (nor is one waiting)
  // counts one toward N, so the fault latches in the N-th such period of the
  // joint's clock after the last fresh sample (skipped periods count too:
  // hrt_on_missed_periods), and this period's command is already torque off.
  void hrt_supervise_period() noexcept;
  // The process is going away: tell the amplifier the torque is off now
  // rather than leaving it to its watchdog.
  void disable_amplifier() noexcept;
  // HARD-REAL-TIME. The driver saw no SYNC for safety.sync_timeout_s.
  void hrt_on_sync_timeout() noexcept;
  // HARD-REAL-TIME. Real-time mode: the loop overran and skipped n periods of
  // the joint's own clock. They count toward the sensor supervision like held
  // periods (the joint did not look); N in a row made of skipped periods only
  // latch kTimingOverrun, a streak that also holds a looked-at period without
  // a sample the sensor fault.
  void hrt_on_missed_periods(uint32_t n) noexcept;
  // HARD-REAL-TIME. The driver passes the CAN port's state after each frame.
  // Entering bus-off latches kBusOff when operational (the amplifier no
  // longer hears us; its watchdog zeroes the torque); leaving it announces a
  // latched kBusOff again (EMCY 0x8140 "bus off recovered": the first EMCY
  // could not be sent).
  void hrt_on_bus_state(CanBusState state) noexcept;
  // HARD-REAL-TIME. Real-time mode: a period of the joint's own clock passed
  // without a SYNC. Opens the next cycle (index extrapolated from the last
  // SYNC: +1) so hrt_run_cycle() holds the data and supervision counts it; N such
  // cycles latch kSensorTimeout. No-op before the first SYNC.
  void hrt_local_tick() noexcept;
  // Announces the node while no SYNC drives it (the heartbeat producer of
  // CiA 301): a bench master that starts later still finds every joint.
  void hrt_idle_heartbeat() noexcept { send_heartbeat(); }
  // Timing figures the driver measured, for STATUS page 1 (microseconds).
  void hrt_set_timing(uint32_t wake_p99_us, uint32_t wake_max_us, uint32_t compute_max_us) noexcept;

  NmtState nmt_state() const noexcept { return state_.nmt(); }
  DriveState drive_state() const noexcept { return state_.drive(); }
  FaultCode fault() const noexcept { return state_.fault(); }
  uint8_t active_limits() const noexcept { return active_limits_; }
  const ModuleCounters& counters() const noexcept { return counters_; }
  const control::ControlOutput& last_output() const noexcept { return out_; }
  const control::JointMeasurement& last_sample() const noexcept { return sample_; }
  double last_torque_nm() const noexcept { return tau_sent_; }
  uint32_t sync_cycle() const noexcept { return sync_cycle_; }
  // Authenticated bus: the highest master epoch taken (a driver keeps it).
  uint32_t auth_epoch() const noexcept { return auth_.epoch(); }
  double time_s() const noexcept { return sync_cycle_ * cfg_.control.period_s; }
  uint8_t node() const noexcept { return cfg_.node; }
  // The contact monitor after the last cycle the law stepped (docs/interaction.md).
  const interaction::ContactReport& contact_report() const noexcept { return contact_.report(); }
  const interaction::YieldPolicy& yield_policy() const noexcept { return yield_; }

 private:
  void hrt_dispatch(const CanFrame& f, FrameKind kind) noexcept;
  void on_nmt(const NmtMsg& m) noexcept;
  void on_sync(uint32_t cycle) noexcept;
  void open_cycle(uint32_t cycle) noexcept;
  void on_sensor(const CanFrame& f) noexcept;
  // A frame on one of this node's own transmit ids (not one it sent).
  void on_own_id_frame(const CanFrame& f, MessageType type) noexcept;
  // The motor encoder's frame of the open cycle (joint_module_motor.cc).
  void on_motor(const CanFrame& f) noexcept;
  // The sample of the open cycle becomes the joint's measurement (angle,
  // torque, velocity since the last one).
  void take_sample(const SensorMsg& m) noexcept;
  void enter_fault(FaultCode code, uint32_t detail) noexcept;
  void enter_preop() noexcept;
  void start_operation() noexcept;
  void start_identification() noexcept;
  void hrt_run_identification() noexcept;
  // The monitor on the law's step; the yielding policy may change what is applied.
  void hrt_interaction() noexcept;
  void send_command(double tau_nm, bool enable) noexcept;
  void send_heartbeat() noexcept;
  void send_status() noexcept;
  void send_contact(const interaction::ContactReport& c) noexcept;
  void send_emcy(FaultCode code, uint32_t detail) noexcept;
  void send(const CanFrame& f) noexcept;
  // Authenticated bus: f checked and cut to its FD frame in *plain (true), or
  // refused and counted (false); frames never authenticated pass as they are.
  bool authenticated(const CanFrame& f, FrameKind kind, CanFrame* plain) noexcept;
  void on_auth_failure() noexcept;
  // Signs the node's own frame of this cycle; false: not sendable.
  bool sign(CanFrame* f) noexcept;

  JointModuleConfig cfg_;
  CanPort* port_;
  control::ControllerSlot slot_;
  interaction::ContactMonitor contact_;
  interaction::YieldPolicy yield_;
  IdentificationMode identification_;
  AliveCounterCheck sensor_alive_, motor_alive_;
  AliveCounter command_alive_, status_alive_, contact_alive_;
  // What the last CONTACT frame said: a change of these sends the next.
  bool contact_sent_active_ = false;
  interaction::ContactClass contact_sent_class_ = interaction::ContactClass::kNone;
  uint32_t contact_sent_episodes_ = 0;
  DriveStateMachine state_;        // NMT, drive state, latched fault
  SensorSupervision supervision_;  // cycles without a fresh valid sample
  FrozenSensorCheck frozen_;       // a reading that stopped changing
  uint8_t active_limits_ = 0;
  // Cycle bookkeeping.
  bool synced_ = false, fresh_ = false, stepped_ = true;
  bool supervise_by_period_ = false;  // real-time mode: hrt_supervise_by_period()
  uint64_t fresh_runs_at_check_ = 0;  // cycles - held_cycles, as hrt_supervise_period() accounted
  bool auto_started_ = false;         // --auto-start fires once per process
  bool start_pending_ = false;        // NMT start came before the first valid sample
  uint32_t sync_cycle_ = 0;
  bool have_sync_counter_ = false;
  uint32_t last_sync_counter_ = 0;  // the master's, from SYNC frames only (not local ticks)
  bool bus_off_ = false;
  uint32_t fault_detail_ = 0;  // the latched fault's EMCY detail (sent again on a refused start)
  uint32_t status_phase_ = 0;
  uint8_t status_page_ = 0;
  // Last valid measurement (held when a cycle has none).
  bool have_sample_ = false;
  control::JointMeasurement sample_{};
  double prev_q_ = 0.0;
  uint32_t sample_cycle_ = 0;  // SYNC cycle of the last valid sample
  bool have_motor_ = false;    // a valid motor encoder sample, of cycle motor_cycle_
  double motor_theta_ = 0.0;
  uint32_t motor_cycle_ = 0;
  uint32_t law_cycle_ = 0;  // SYNC cycle the law last stepped at (or was reset at)
  static constexpr uint32_t kMaxCoastPeriods = 64;
  // Duplicate node id (see the top): frames on our ids, and when the last came.
  static constexpr uint32_t kDuplicateFrames = 3;
  static constexpr uint32_t kDuplicateGapCycles = 100;
  uint32_t own_id_frames_ = 0;
  uint32_t own_id_frame_cycle_ = 0;
  double velocity_ = 0.0;  // for limits and the damping fallback
  control::ControlOutput out_{};
  double tau_sent_ = 0.0;
  StatusTiming timing_{};
  ModuleCounters counters_{};
  auth::Session auth_;
  auth::FailureRun auth_failures_;
};

}  // namespace mrm::module
