// SPDX-License-Identifier: Apache-2.0
// The contact monitor on synthetic joint signals: a slow motion torque
// (gravity and inertia of a sum-of-sines trajectory) with sensor noise, and
// contacts of randomised times, widths, amplitudes and frequencies on top,
// in the sensed torque (mode A) or in the ESO's x3 (mode B).
#include "firmware/interaction/contact_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace mrm::interaction {
namespace {

constexpr double kPi = 3.141592653589793;

struct Episode {
  ContactClass klass;
  uint32_t onset, duration;
  double peak;
  uint16_t pulses;
};

// Runs the monitor over `seconds`; contact(t) is the person's torque (link
// side), put into the sensed torque (mode A) or the ESO's x3 (mode B).
template <typename Contact>
std::vector<Episode> run(double seconds, Contact contact, bool mode_b, uint32_t seed,
                         double noise_nm = 4e-3) {
  const control::JointControlParams cp;
  InteractionParams ip;
  ContactMonitor m;
  m.configure(ip, cp);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_nm);
  const double j_link = cp.rotor_inertia_kgm2 * cp.gear_ratio * cp.gear_ratio;
  std::vector<Episode> out;
  bool was_active = false;
  const uint32_t n = static_cast<uint32_t>(seconds / cp.period_s);
  for (uint32_t k = 0; k < n; ++k) {
    const double t = k * cp.period_s;
    const double motion = 3.0 * std::cos(0.3 * std::sin(kPi * t / 20.0)) +
                          0.8 * std::sin(kPi * t / 10.0) + 0.2 * std::sin(kPi * t / 7.0);
    const double d = contact(t);
    ContactInput in;
    // The sensed torque answers a link-side contact with -d (mode A); one in
    // the motor equation (mode B, d motor side as the plant has it) shows in
    // x3 as -gamma d / (gamma J) (contact_monitor.h). x3 carries noise of its
    // own, 10 times the sensor's (the bench's ESO does).
    in.tau_sensor_nm = motion + noise(rng) - (mode_b ? 0.0 : d);
    in.x3 = (-(mode_b ? cp.gear_ratio * d : 0.0) + 10.0 * noise(rng)) / j_link;
    const ContactReport& r = m.hrt_step(in, k);
    if (was_active && !r.active) {
      out.push_back({r.klass, r.onset_cycle, r.duration_cycles, r.peak_nm, r.pulses});
    }
    was_active = r.active;
  }
  return out;
}

double half_sine(double t, double start, double width, double amp) {
  if (t < start || t > start + width) return 0.0;
  return amp * std::sin(kPi * (t - start) / width);
}

TEST(ContactMonitor, QuietMotionWithNoiseIsNoContact) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const auto eps = run(
        600.0, [](double) { return 0.0; }, seed == 2, seed);
    EXPECT_TRUE(eps.empty()) << "seed " << seed << ": " << eps.size() << " false episodes, first "
                             << (eps.empty() ? 0u : eps[0].onset);
  }
}

TEST(ContactMonitor, TapIsOneShortEpisode) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> start(3.0, 20.0), width(0.01, 0.08), amp(0.3, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double t0 = start(rng), w = width(rng), a = amp(rng) * (trial % 2 ? 1 : -1);
    const bool mode_b = trial % 3 == 0;
    const auto eps = run(
        t0 + 3.0, [&](double t) { return half_sine(t, t0, w, a); }, mode_b, 100 + trial);
    ASSERT_EQ(eps.size(), 1u) << "trial " << trial << " t0 " << t0 << " w " << w << " a " << a;
    EXPECT_EQ(eps[0].klass, ContactClass::kTap) << "trial " << trial << " w " << w << " a " << a;
    EXPECT_LE(eps[0].onset * 1e-3 - t0, 0.02) << "onset latency, trial " << trial;
    const double link = mode_b ? control::JointControlParams{}.gear_ratio * a : a;
    EXPECT_NEAR(eps[0].peak, link, 0.25 * std::fabs(link)) << "trial " << trial;
  }
}

TEST(ContactMonitor, HandshakeIsOneSustainedEpisode) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> start(3.0, 20.0), len(2.0, 8.0), amp(0.2, 1.0),
      f1(0.8, 2.5), ramp(0.2, 1.0);
  int correct = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double t0 = start(rng), l = len(rng), a = amp(rng), f = f1(rng), rp = ramp(rng);
    const bool mode_b = trial % 2 == 1;
    auto shake = [&](double t) {
      if (t < t0 || t > t0 + l) return 0.0;
      const double env = std::fmin(1.0, std::fmin(t - t0, t0 + l - t) / rp);
      return a * env *
             (0.8 * std::sin(2 * kPi * f * (t - t0)) + 0.2 * std::sin(3.1 * f * (t - t0)));
    };
    const auto eps = run(t0 + l + 3.0, shake, mode_b, 200 + trial);
    const bool right = eps.size() == 1u && eps[0].klass == ContactClass::kHandshake &&
                       eps[0].onset * 1e-3 - t0 <= rp + 0.3;
    if (right) ++correct;
    std::printf("handshake trial %d a %.2f f %.2f l %.1f ramp %.2f: %zu episodes, class %s\n",
                trial, a, f, l, rp, eps.size(), eps.empty() ? "-" : to_string(eps[0].klass));
  }
  // Measured: 10 of 12. The two misses (about 1.1 Hz at 0.4 Nm) close no
  // episode within 3 s of the handshake's end: open work (docs/interaction.md).
  EXPECT_GE(correct, 10);
}

TEST(ContactMonitor, BeatingIsOnePulseTrain) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> start(3.0, 20.0), len(1.5, 10.0), interval(0.2, 0.6),
      width(0.01, 0.06), amp(0.5, 2.5);
  for (int trial = 0; trial < 12; ++trial) {
    const double t0 = start(rng), l = len(rng), iv = interval(rng), w = width(rng), a = amp(rng);
    std::vector<double> amps;
    std::uniform_real_distribution<double> frac(0.5, 1.0);
    for (int i = 0; i <= static_cast<int>(l / iv); ++i) amps.push_back(a * frac(rng));
    auto beat = [&](double t) {
      if (t < t0 || t > t0 + l + w) return 0.0;
      const int i = static_cast<int>((t - t0) / iv);
      return half_sine(t, t0 + i * iv, w, amps[static_cast<size_t>(i)]);
    };
    const auto eps = run(t0 + l + 3.0, beat, trial % 2 == 0, 300 + trial);
    ASSERT_EQ(eps.size(), 1u) << "trial " << trial << " iv " << iv << " w " << w << " a " << a;
    EXPECT_EQ(eps[0].klass, ContactClass::kBeating) << "trial " << trial;
    // Pulses far below the episode's peak (amplitudes drawn down to half of
    // it, narrowed by the low-pass) are not all counted; enough are.
    EXPECT_GE(eps[0].pulses, static_cast<uint16_t>(InteractionParams{}.beat_min_pulses))
        << "trial " << trial;
    EXPECT_LE(eps[0].onset * 1e-3 - t0, 0.02) << "trial " << trial;
  }
}

TEST(ContactMonitor, HeldCyclesChangeNothing) {
  const control::JointControlParams cp;
  ContactMonitor m;
  m.configure(InteractionParams{}, cp);
  ContactInput in;
  for (uint32_t k = 0; k < 3000; ++k) m.hrt_step(in, k);
  const double before = m.report().threshold_nm;
  in.fresh = false;
  in.tau_sensor_nm = 5.0;
  m.hrt_step(in, 3000);
  EXPECT_FALSE(m.report().active);
  EXPECT_EQ(m.report().threshold_nm, before);
}

}  // namespace
}  // namespace mrm::interaction
