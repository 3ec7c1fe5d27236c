// Human-contact ("emotional pHRI") disturbance profiles of the paper's Table 2
// (docs/control-law.md): handshakes (smooth 1-2 Hz oscillation with ramps), taps
// (30 ms half-sine pulses) and beating (a pulse train with seeded amplitudes).
// One profile is a sorted list of events; evaluation is a binary search.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mrm::sim {

struct HandshakeSpec {
  double start_s = 0.0, end_s = 0.0;
  double amplitude_nm = 0.3;
  double ramp_s = 1.0;
  double freq_min_hz = 1.0, freq_max_hz = 2.0;
};

struct PulseTrainSpec {  // one tap is a train of one pulse
  double start_s = 0.0, end_s = 0.0;
  double interval_s = 0.4;
  double width_s = 0.03;
  double amplitude_nm = 1.0;
  double amplitude_min_frac = 1.0;  // amplitudes drawn from U[frac, 1] * amplitude
};

struct DisturbanceEvent {
  enum Kind : uint8_t { kHandshake, kPulse } kind;
  double start_s, end_s;
  double amplitude_nm;
  double ramp_s;        // handshake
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
                     const std::vector<PulseTrainSpec>& pulses, uint64_t seed);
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
