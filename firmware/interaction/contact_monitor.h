// SPDX-License-Identifier: Apache-2.0
// The joint's interaction monitor (docs/interaction.md): from what the law
// already computes it estimates the torque a person puts on the link,
// detects a contact's onset and classifies each episode as a tap (one short
// pulse), a beating (a train of short pulses) or a handshake (sustained or
// oscillating contact), with onset, duration, peak and a counter.
//
// Two channels, LINK side, each a residual over a baseline
// (residual_channel.h): the sensed torque -tau_s, where a contact on the
// link (mode A) shows, and the observer's -gamma J x3, where one in the motor
// equation (mode B, unsensed) shows, gamma times its motor-side torque. Each
// has its own threshold: the larger of a floor and onset_sigma times its
// noise RMS in quiet cycles. The sensed channel's floor is a share of the
// link torque capacity; the observer's is x3_floor_friction times the
// module's friction estimate (link side), because the friction misfit at a
// velocity reversal swings x3 by about that much. The channel further above
// its threshold gives the estimate. The baselines (baseline_hz) take up the
// motion's own torque (gravity, link inertia), slow against a touch. A lobe
// starts where the estimate crosses its threshold; an episode is its lobes
// until gap_s of quiet.
//
// HARD-REAL-TIME: hrt_step() allocates nothing, locks nothing, throws nothing.
#pragma once

#include <cstdint>

#include "firmware/control/joint_params.h"
#include "firmware/interaction/interaction_params.h"
#include "firmware/interaction/residual_channel.h"
#include "firmware/util/named_enum.h"

namespace mrm::interaction {

// clang-format off
#define MRM_CONTACT_CLASSES(C) \
  C(kNone,      "none")        \
  C(kTap,       "tap")         \
  C(kHandshake, "handshake")   \
  C(kBeating,   "beating")
// clang-format on
MRM_NAMED_ENUM(ContactClass, MRM_CONTACT_CLASSES)

// One cycle of the joint's own signals.
struct ContactInput {
  double tau_sensor_nm = 0.0;  // sensed joint torque, link side
  double x3 = 0.0;             // the ESO's disturbance estimate [rad/s^2] (0 without an ESO)
  double e_rad = 0.0;          // tracking error q - q_d (recorded, not yet used)
  bool fresh = true;           // a fresh sample: a held cycle is not a measurement
};

// What the monitor says after a cycle. The episode fields describe the open
// episode (active) or else the last one (klass kNone before the first).
struct ContactReport {
  bool active = false;                       // an episode is open
  bool in_lobe = false;                      // |torque| is above the threshold now
  ContactClass klass = ContactClass::kNone;  // open: so far; closed: final
  uint32_t episodes = 0;                     // episodes so far (the open one included)
  uint32_t onset_cycle = 0;                  // cycle of the episode's first threshold crossing
  uint32_t duration_cycles = 0;              // onset to the end of its last lobe (so far)
  uint32_t quiet_cycles = 0;                 // cycles since the last lobe ended (0 in a lobe)
  uint16_t pulses = 0;                       // lobes of the episode
  double torque_nm = 0.0;                    // contact torque estimate now (residual), link side
  double peak_nm = 0.0;                      // the episode's largest |torque|, signed
  double threshold_nm = 0.0;                 // the onset threshold now
};

class ContactMonitor {
 public:
  // The module's law parameters give J, gamma, h and the capacity.
  void configure(const InteractionParams& ip, const control::JointControlParams& cp) noexcept;
  // Forget everything but the configuration (the law was reset).
  void reset() noexcept;
  // HARD-REAL-TIME. One control cycle; `cycle` is the joint's cycle index.
  const ContactReport& hrt_step(const ContactInput& in, uint32_t cycle) noexcept;
  const ContactReport& report() const noexcept { return report_; }

 private:
  void hrt_open_lobe(double r, uint32_t cycle) noexcept;
  void hrt_close_lobe(uint32_t cycle) noexcept;
  void hrt_classify() noexcept;

  // Configuration.
  double motor_to_link_ = 0.0;  // gamma J: J x3 link side
  double release_ = 0.5;
  double peak_gain_ = 0.0, peak_decay_ = 1.0, peak_rise_ = 0.0;  // the envelope's
  uint32_t start_cycles_ = 0, settle_cycles_ = 0, gap_cycles_ = 1, min_lobe_cycles_ = 1;
  uint32_t tap_max_cycles_ = 1, beat_pulses_ = 3;
  // State.
  uint32_t steps_ = 0;
  ResidualChannel sensed_;    // -tau_s
  ResidualChannel observed_;  // -gamma J x3
  double lobe_peak_ = 0.0;    // |torque| peak of the open lobe
  // The lobe now open (if in_lobe) and the candidate episode.
  int lobe_sign_ = 0;
  uint32_t lobe_start_ = 0;
  bool candidate_ = false;     // a crossing not yet min_lobe long
  bool long_lobe_ = false;     // a lobe of the episode exceeded tap_max
  uint16_t alternations_ = 0;  // sign changes between consecutive lobes
  int last_lobe_sign_ = 0;
  uint32_t last_lobe_end_ = 0;
  uint32_t closed_pulses_ = 0;
  uint32_t cand_onset_ = 0;
  double cand_peak_ = 0.0;
  ContactReport report_{};
};

}  // namespace mrm::interaction
