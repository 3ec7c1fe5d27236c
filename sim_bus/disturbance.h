// SPDX-License-Identifier: Apache-2.0
// Human-contact ("emotional pHRI") disturbance profiles of the paper's Table 2
// (docs/control-law.md): handshakes (smooth 1-2 Hz oscillation with ramps), taps
// (30 ms half-sine pulses) and beating (a pulse train with seeded amplitudes),
// and a slow push (a smooth rise, a hold, a smooth fall: no Table 2 shape, for
// the randomised evaluation). One profile is a sorted list of events;
// evaluation is a binary search.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/control/param_table.h"

// clang-format off
// X(name, default, min, max, unit, doc). The loader also holds each entry to
// the bounds its doc names (end after start, amplitude within the situation's
// disturbance_bound_nm, ...).
#define MRM_HANDSHAKE_PARAMS(X, E)                                                                \
  X(start_s,      0.0, 0.0,  1e5,   "s",  "start")                                                \
  X(end_s,        0.0, 0.0,  1e5,   "s",  "end, at or after start_s")                             \
  X(amplitude_nm, 0.3, 0.0,  100.0, "Nm", "amplitude, within the situation's disturbance_bound_nm") \
  X(ramp_s,       1.0, 1e-3, 1e5,   "s",  "ramp up and down, at most half the length + 1 ms")     \
  X(freq_min_hz,  1.0, 0.01, 100.0, "Hz", "lowest frequency")                                     \
  X(freq_max_hz,  2.0, 0.01, 100.0, "Hz", "highest frequency, at least freq_min_hz")

#define MRM_PULSE_TRAIN_PARAMS(X, E)                                                              \
  X(start_s,            0.0,  0.0,  1e5,   "s",  "first pulse")                                   \
  X(end_s,              0.0,  0.0,  1e5,   "s",  "last pulse, at or after start_s")               \
  X(interval_s,         0.4,  1e-3, 1e5,   "s",  "pulse spacing")                                 \
  X(width_s,            0.03, 1e-4, 1e5,   "s",  "pulse width, at most interval_s")               \
  X(amplitude_nm,       1.0,  0.0,  100.0, "Nm", "amplitude, within the situation's disturbance_bound_nm") \
  X(amplitude_min_frac, 1.0,  0.0,  1.0,   "1",  "amplitudes drawn from U[frac, 1] * amplitude_nm")

#define MRM_PUSH_PARAMS(X, E)                                                                     \
  X(start_s,      0.0, 0.0,  1e5,   "s",  "start of the rise")                                     \
  X(end_s,        0.0, 0.0,  1e5,   "s",  "end of the fall, at least start_s + 2 ramp_s")          \
  X(amplitude_nm, 0.3, -100.0, 100.0, "Nm", "held torque (either sign)")                           \
  X(ramp_s,       1.0, 1e-3, 1e5,   "s",  "rise and fall time (smoothstep)")
// clang-format on

namespace mrm::sim {

struct HandshakeSpec {
  MRM_PARAM_MEMBERS(MRM_HANDSHAKE_PARAMS)
};

struct PulseTrainSpec {  // one tap is a train of one pulse
  MRM_PARAM_MEMBERS(MRM_PULSE_TRAIN_PARAMS)
};

const control::ParamInfo<HandshakeSpec>* handshake_param_table(size_t* count) noexcept;
struct PushSpec {
  MRM_PARAM_MEMBERS(MRM_PUSH_PARAMS)
};

const control::ParamInfo<PulseTrainSpec>* pulse_train_param_table(size_t* count) noexcept;
const control::ParamInfo<PushSpec>* push_param_table(size_t* count) noexcept;

struct DisturbanceEvent {
  enum Kind : uint8_t { kHandshake, kPulse, kPush } kind;
  double start_s, end_s;
  double amplitude_nm;
  double ramp_s;        // handshake, push
  double f1_hz, f2_hz;  // handshake components (0.8 and 0.2 of the amplitude)
  double phase2_rad;
};

// An event window for the metrics: [start, end] of what a human did.
struct EventWindow {
  double start_s, end_s;
  const char* kind;
};

class DisturbanceProfile {
 public:
  DisturbanceProfile() = default;
  DisturbanceProfile(const std::vector<HandshakeSpec>& handshakes,
                     const std::vector<PulseTrainSpec>& pulses, uint64_t seed,
                     const std::vector<PushSpec>& pushes = {});
  // Torque [Nm] at time t (before the per-joint gain).
  double operator()(double t) const;
  // Merged windows of the events (a beating train is one window).
  const std::vector<EventWindow>& windows() const { return windows_; }
  const std::vector<DisturbanceEvent>& events() const { return events_; }

 private:
  std::vector<DisturbanceEvent> events_;  // sorted by start
  std::vector<EventWindow> windows_;
  double max_duration_s_ = 0.0;
};

}  // namespace mrm::sim
