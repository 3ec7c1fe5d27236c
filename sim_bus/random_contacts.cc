// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/random_contacts.h"

#include <algorithm>
#include <cmath>

#include "sim_bus/random.h"

namespace mrm::sim {

namespace {

// Shape weights (sum 1): the three classes most, the two other shapes less.
constexpr double kTapW = 0.18, kBurstW = 0.10, kHandshakeW = 0.22, kBeatingW = 0.22,
                 kPushW = 0.14;  // the half-sine takes the rest (0.14)

double sign(Random* rng) { return rng->uniform() < 0.5 ? -1.0 : 1.0; }

PulseTrainSpec one_pulse(double t, double width, double amp) {
  PulseTrainSpec p;
  p.start_s = t;
  p.end_s = t;
  p.interval_s = std::max(1.0, width);
  p.width_s = width;
  p.amplitude_nm = amp;
  p.amplitude_min_frac = 1.0;
  return p;
}

}  // namespace

RandomContacts random_contacts(const RandomContactsSpec& spec, uint64_t seed) {
  Random rng(seed * 0x2545f4914f6cdd1dULL + 0x51);
  RandomContacts out;
  double t = spec.first_s + rng.uniform(0.0, spec.quiet_max_s - spec.quiet_min_s);
  const double last_end = spec.duration_s - spec.tail_s;
  for (;;) {
    const double pick = rng.uniform();
    std::vector<TruthEpisode> eps;
    Contacts c;
    if (pick < kTapW) {
      const double w = rng.uniform(0.015, 0.08), a = sign(&rng) * rng.uniform(0.8, 2.2);
      c.pulses.push_back(one_pulse(t, w, a));
      eps.push_back({TruthClass::kTap, "tap", t, t + w, std::fabs(a)});
    } else if (pick < kTapW + kBurstW) {
      const int taps = 2 + static_cast<int>(rng.uniform() < 0.5);
      double s = t;
      for (int k = 0; k < taps; ++k) {
        const double w = rng.uniform(0.015, 0.08), a = sign(&rng) * rng.uniform(0.8, 2.2);
        c.pulses.push_back(one_pulse(s, w, a));
        eps.push_back({TruthClass::kTap, "burst-tap", s, s + w, std::fabs(a)});
        s += rng.uniform(1.0, 2.0);
      }
    } else if (pick < kTapW + kBurstW + kHandshakeW) {
      HandshakeSpec h;
      h.start_s = t;
      h.end_s = t + rng.uniform(3.0, 10.0);
      h.amplitude_nm = rng.uniform(0.15, 0.4);
      h.ramp_s = rng.uniform(0.3, 1.2);
      h.freq_min_hz = rng.uniform(0.8, 1.5);
      h.freq_max_hz = h.freq_min_hz + rng.uniform(0.3, 1.0);
      c.handshakes.push_back(h);
      eps.push_back({TruthClass::kHandshake, "handshake", h.start_s, h.end_s, h.amplitude_nm});
    } else if (pick < kTapW + kBurstW + kHandshakeW + kBeatingW) {
      PulseTrainSpec p;
      p.start_s = t;
      p.interval_s = rng.uniform(0.25, 0.6);
      const int count = 6 + static_cast<int>(rng.uniform(0.0, 35.0));
      p.end_s = t + (count - 1) * p.interval_s;
      p.width_s = rng.uniform(0.02, 0.05);
      p.amplitude_nm = sign(&rng) * rng.uniform(0.6, 1.3);
      p.amplitude_min_frac = rng.uniform(0.5, 1.0);
      c.pulses.push_back(p);
      eps.push_back(
          {TruthClass::kBeating, "beating", t, p.end_s + p.width_s, std::fabs(p.amplitude_nm)});
    } else if (pick < kTapW + kBurstW + kHandshakeW + kBeatingW + kPushW) {
      PushSpec p;
      p.start_s = t;
      p.ramp_s = rng.uniform(0.5, 2.0);
      p.end_s = t + 2.0 * p.ramp_s + rng.uniform(0.5, 3.0);
      p.amplitude_nm = sign(&rng) * rng.uniform(0.2, 0.8);
      c.pushes.push_back(p);
      eps.push_back({TruthClass::kOther, "push", t, p.end_s, std::fabs(p.amplitude_nm)});
    } else {
      const double w = rng.uniform(0.15, 1.0), a = sign(&rng) * rng.uniform(0.3, 1.2);
      c.pulses.push_back(one_pulse(t, w, a));
      eps.push_back({TruthClass::kOther, "half-sine", t, t + w, std::fabs(a)});
    }
    if (eps.back().end_s > last_end) break;
    for (const auto& h : c.handshakes) out.contacts.handshakes.push_back(h);
    for (const auto& p : c.pulses) out.contacts.pulses.push_back(p);
    for (const auto& p : c.pushes) out.contacts.pushes.push_back(p);
    out.episodes.insert(out.episodes.end(), eps.begin(), eps.end());
    t = eps.back().end_s + rng.uniform(spec.quiet_min_s, spec.quiet_max_s);
  }
  return out;
}

}  // namespace mrm::sim
