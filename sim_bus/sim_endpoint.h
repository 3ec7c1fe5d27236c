// SPDX-License-Identifier: Apache-2.0
// The simulated modules' face on the bus: the SYNC producer, the sensor board
// (SENSOR frames) and the linear power amplifier (COMMAND frames). It checks
// every command frame (id, length, CRC, alive counter, cycle echo), counts
// what it rejects, and like a real amplifier has a command watchdog: no valid
// command for watchdog_cycles cycles and that joint's torque goes to zero.
// The same code serves the in-process runner and mrm-sim on a real bus.
//
// HARD-REAL-TIME: the hrt_ functions (fixed-size state and the firmware's codec).
#pragma once

#include <cstdint>

#include "firmware/auth/cmac.h"
#include "firmware/ports/can_frame.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "firmware/util/counter_table.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

// What the simulated amplifiers count (firmware/util/counter_table.h): the
// fields, mrm-sim's stats and printout, the "sim" anomaly counters of every
// run. X(name, label, kind, meaning)
#define MRM_ENDPOINT_COUNTERS(X)                                                             \
  X(commands_ok, "commands ok", kCount, "valid commands for the open cycle")                 \
  X(rejected, "rejected", kAnomaly, "bad CRC / length / field / stale counter / unknown id") \
  X(bad_crc, "crc", kCause, "refused: the E2E CRC")                                          \
  X(bad_length, "len", kCause, "refused: the length")                                        \
  X(stale, "stale", kCause, "refused: the alive counter (repeated, out of sequence)")        \
  X(bad_field, "field", kCause, "refused: a field out of range or a reserved bit set")       \
  X(unknown_id, "unknown", kCause,                                                           \
    "refused: an unknown id, a node beyond the bench, a frame not in the bus format")        \
  X(late, "late", kAnomaly, "valid but answering another cycle")                             \
  X(missed, "missed", kAnomaly, "joint-cycles closed without a command")                     \
  X(doubled, "doubled", kAnomaly,                                                            \
    "joint-cycles with two different valid commands (two controllers, one id): torque off")  \
  X(implausible, "implausible", kAnomaly,                                                    \
    "valid commands refused as implausible (beyond the torque limit, after a fault EMCY)")   \
  X(watchdog_trips, "watchdog_trips", kAnomaly,                                              \
    "a joint's command watchdog tripped (torque zero)")                                      \
  X(auth_failed, "auth", kAnomaly,                                                           \
    "authenticated bus: COMMANDs (and SYNCs from the bus) refused by tag, freshness, length")

struct EndpointCounters {
  MRM_ENDPOINT_COUNTERS(MRM_COUNTER_FIELD)
};

template <typename F>
constexpr void for_each_counter(const EndpointCounters& c, F&& f) {
  MRM_ENDPOINT_COUNTERS(MRM_COUNTER_VISIT)
}

// Fault injection on the sensor frames the endpoint sends (tests only).
struct SensorFaultInjection {
  int joint = 0;  // 1-based; 0 = none
  uint32_t from_cycle = 0;
  uint32_t cycles = 0;
  // kFrozen: the sensor board sends on (fresh alive counter, right Cycle
  // byte, good CRC) the reading of its last frame before the window.
  // kPayload: a corrupted payload whose CRC is valid (corrupted before the
  // CRC was computed, or a CRC collision): the position off by kPayloadStep_rad.
  // kCommandPayload: the joint's COMMAND as the amplifier receives it, its
  // torque field's bit kCommandBit (the sign) flipped, CRC valid (the same
  // corruption on the other direction; tests of the plausibility check).
  enum Kind : uint8_t {
    kBadCrc,
    kStaleCounter,
    kDrop,
    kFrozen,
    kPayload,
    kCommandPayload
  } kind = kBadCrc;
  static constexpr double kPayloadStep_rad = 0.05;
  static constexpr int kCommandBit = 15;  // a torque t becomes t - 0.655 Nm
};

// The amplifier's plausibility check on a valid COMMAND (set_torque_limit):
// the joint's law clips at the module's limit, so a torque beyond it (one
// count of the wire's resolution aside) is no command a joint sends; and a
// joint whose EMCY said it faulted enables no torque until its EMCY 0x0000
// (the reset). A refused command is a missed one: the torque holds and the
// watchdog counts. No bound on the step between two commands: a quarter of
// the limit refused the law's own steps at high friction (its compensation
// flips sign with the velocity) and friction_drift_test's delighting run
// tracked 0.435 rad off.

class SimEndpoint {
 public:
  // fmt: the bench's bus format (bench.bus.format); the frames it sends are
  // in it and it takes only frames in it.
  SimEndpoint(int joints, uint32_t watchdog_cycles, BusFormat fmt = kClassic);
  void set_fault_injection(const SensorFaultInjection& f) { inject_ = f; }
  // Joint i's (0-based) torque limit: its commands are checked (see above).
  void set_torque_limit(int i, double tau_max_nm) noexcept { limit_[i] = tau_max_nm; }
  // Authenticated bus (firmware/auth, PROTOCOL.md "Authentication"): the
  // SYNC signed with the master's key (node 0), each joint's SENSOR signed
  // and COMMAND checked with its own (keys[i] for joint i + 1), all under
  // this epoch. False: a key mbedTLS refused (then nothing is signed).
  bool enable_auth(const uint8_t (*keys)[auth::kKeyBytes], const uint8_t* master,
                   uint32_t epoch) noexcept;
  bool authenticating() const noexcept { return auth_; }
  uint32_t epoch() const noexcept { return epoch_; }
  // HARD-REAL-TIME. A SYNC from the bus (mrm-sim --modules-only): decoded,
  // and on an authenticated bus first checked under the master's key with
  // its (epoch, counter) above the last taken; false: not a SYNC to follow.
  bool hrt_take_sync(const CanFrame& f, SyncMsg* out) noexcept;
  // HARD-REAL-TIME. Signs an NMT of the bench master (node 0's key, or the
  // addressed joint's) with the next sequence; false when not authenticating.
  bool hrt_sign_nmt(CanFrame* f) noexcept;
  CanFrame hrt_sync_frame(uint32_t cycle) noexcept;
  // The sensor frame of joint i (0-based) for `cycle`; false when injection drops it.
  // HARD-REAL-TIME. Joint i's MOTOR frame (a module with a motor encoder):
  // the link-equivalent rotor angle, quantized by the frame. No fault injection.
  void hrt_motor_frame(int i, uint32_t cycle, double theta_rad, CanFrame* out) noexcept;
  bool hrt_sensor_frame(int i, uint32_t cycle, double position_rad, double torque_nm,
                        CanFrame* out) noexcept;
  // Any frame from the bus; commands for the open cycle are kept.
  void hrt_on_frame(const CanFrame& f) noexcept;
  bool hrt_all_commands() const noexcept;
  // Closes the cycle: the torque for each joint (held over a missing command,
  // zero once the watchdog trips or when the joint disabled the amplifier).
  void hrt_close_cycle(double* tau_nm) noexcept;
  const EndpointCounters& counters() const noexcept { return c_; }
  BusFormat format() const noexcept { return fmt_; }

 private:
  int n_;
  uint32_t watchdog_;
  BusFormat fmt_;
  uint32_t cycle_ = 0;
  SensorFaultInjection inject_;
  AliveCounter sensor_alive_[kMaxJoints], motor_alive_[kMaxJoints];
  uint8_t last_alive_[kMaxJoints] = {};
  double last_position_[kMaxJoints] = {},
         last_torque_[kMaxJoints] = {};  // the last frame's reading
  AliveCounterCheck command_alive_[kMaxJoints];
  bool got_[kMaxJoints] = {};
  // A second, different valid command for the open cycle: both refused.
  bool doubled_[kMaxJoints] = {};
  CommandMsg taken_[kMaxJoints] = {};  // the command the open cycle took
  bool tripped_[kMaxJoints] = {};
  double tau_[kMaxJoints] = {};
  bool enabled_[kMaxJoints] = {};
  uint32_t silent_[kMaxJoints] = {};
  double limit_[kMaxJoints] = {};  // 0: unchecked
  bool faulted_[kMaxJoints] = {};  // the joint's EMCY said a fault, no reset since
  EndpointCounters c_;
  bool hrt_plausible(int i, const CommandMsg& m) noexcept;
  bool auth_ = false;
  uint32_t epoch_ = 0, nmt_sequence_ = 0;
  bool have_sync_ = false;
  uint32_t last_sync_ = 0;
  auth::Cmac master_key_;
  auth::Cmac joint_key_[kMaxJoints];
};

}  // namespace mrm::sim
