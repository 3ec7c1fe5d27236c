// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/disturbance.h"

#include <algorithm>
#include <cmath>

#include "sim_bus/random.h"

namespace mrm::sim {

MRM_DEFINE_PARAM_TABLE(handshake_param_table, HandshakeSpec, MRM_HANDSHAKE_PARAMS)
MRM_DEFINE_PARAM_TABLE(pulse_train_param_table, PulseTrainSpec, MRM_PULSE_TRAIN_PARAMS)
MRM_DEFINE_PARAM_TABLE(push_param_table, PushSpec, MRM_PUSH_PARAMS)

namespace {
// C1 ramp 0 -> 1 over [0, 1].
double smoothstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

DisturbanceEvent event_of(DisturbanceEvent::Kind kind, double start_s, double end_s,
                          double amplitude_nm, double ramp_s) {
  return DisturbanceEvent{kind, start_s, end_s, amplitude_nm, ramp_s, 0.0, 0.0, 0.0};
}
}  // namespace

DisturbanceProfile::DisturbanceProfile(const std::vector<HandshakeSpec>& handshakes,
                                       const std::vector<PulseTrainSpec>& pulses, uint64_t seed,
                                       const std::vector<PushSpec>& pushes) {
  Random rng(seed * 7919 + 17);
  for (const HandshakeSpec& h : handshakes) {
    DisturbanceEvent e =
        event_of(DisturbanceEvent::kHandshake, h.start_s, h.end_s, h.amplitude_nm, h.ramp_s);
    e.f1_hz = rng.uniform(h.freq_min_hz, 0.5 * (h.freq_min_hz + h.freq_max_hz));
    e.f2_hz = rng.uniform(0.5 * (h.freq_min_hz + h.freq_max_hz), h.freq_max_hz);
    e.phase2_rad = rng.uniform(0.0, 2.0 * M_PI);
    events_.push_back(e);
    windows_.push_back({h.start_s, h.end_s, "handshake"});
  }
  for (const PulseTrainSpec& p : pulses) {
    const int count = (p.end_s > p.start_s && p.interval_s > 0.0)
                          ? static_cast<int>(std::floor((p.end_s - p.start_s) / p.interval_s)) + 1
                          : 1;
    for (int k = 0; k < count; ++k) {
      DisturbanceEvent e{};
      e.kind = DisturbanceEvent::kPulse;
      e.start_s = p.start_s + k * p.interval_s;
      e.end_s = e.start_s + p.width_s;
      e.amplitude_nm = p.amplitude_nm * rng.uniform(p.amplitude_min_frac, 1.0);
      events_.push_back(e);
    }
    windows_.push_back({p.start_s, p.start_s + (count - 1) * p.interval_s + p.width_s,
                        count > 1 ? "beating" : "tap"});
  }
  // Pushes draw nothing from rng: the profiles without them stay bit-identical.
  for (const PushSpec& p : pushes) {
    events_.push_back(
        event_of(DisturbanceEvent::kPush, p.start_s, p.end_s, p.amplitude_nm, p.ramp_s));
    windows_.push_back({p.start_s, p.end_s, "push"});
  }
  std::sort(
      events_.begin(), events_.end(),
      [](const DisturbanceEvent& a, const DisturbanceEvent& b) { return a.start_s < b.start_s; });
  std::sort(windows_.begin(), windows_.end(),
            [](const EventWindow& a, const EventWindow& b) { return a.start_s < b.start_s; });
  for (const DisturbanceEvent& e : events_)
    max_duration_s_ = std::max(max_duration_s_, e.end_s - e.start_s);
}

double DisturbanceProfile::operator()(double t) const {
  // O(1) in the common cases: before the first event, after the last one has
  // ended, and (from an interpolated guess of the position in the sorted
  // starts, exact for evenly spaced trains) between events.
  const size_t count = events_.size();
  if (count == 0 || t < events_.front().start_s) return 0.0;
  if (t - events_.back().start_s > max_duration_s_) return 0.0;
  // last: the first event starting after t (std::upper_bound's answer).
  const double first = events_.front().start_s, span = events_.back().start_s - first;
  size_t last = count;
  if (span > 0.0) {
    const double guess = (t - first) / span * static_cast<double>(count - 1);
    last = guess < static_cast<double>(count - 1) ? static_cast<size_t>(guess) + 1 : count;
  }
  auto starts_after = [](double tt, const DisturbanceEvent& e) { return tt < e.start_s; };
  int walk = 0;
  while (last < count && events_[last].start_s <= t && walk < 4) ++last, ++walk;
  while (last > 0 && events_[last - 1].start_s > t && walk < 4) --last, ++walk;
  if (walk >= 4) {  // a poor guess: fall back to the binary search
    last = static_cast<size_t>(std::upper_bound(events_.begin(), events_.end(), t, starts_after) -
                               events_.begin());
  }
  // Events starting after t cannot act; those that started more than the
  // longest duration ago have ended.
  const auto last_it = events_.begin() + static_cast<std::ptrdiff_t>(last);
  double d = 0.0;
  for (auto it = last_it; it != events_.begin();) {
    --it;
    if (t - it->start_s > max_duration_s_) break;
    if (t > it->end_s) continue;
    const double tau = t - it->start_s;
    if (it->kind == DisturbanceEvent::kPulse) {
      d += it->amplitude_nm * std::sin(M_PI * tau / (it->end_s - it->start_s));
    } else if (it->kind == DisturbanceEvent::kPush) {
      d += it->amplitude_nm * smoothstep(tau / it->ramp_s) *
           smoothstep((it->end_s - t) / it->ramp_s);
    } else {
      const double env = smoothstep(tau / it->ramp_s) * smoothstep((it->end_s - t) / it->ramp_s);
      d += it->amplitude_nm * env *
           (0.8 * std::sin(2.0 * M_PI * it->f1_hz * tau) +
            0.2 * std::sin(2.0 * M_PI * it->f2_hz * tau + it->phase2_rad));
    }
  }
  return d;
}

}  // namespace mrm::sim
