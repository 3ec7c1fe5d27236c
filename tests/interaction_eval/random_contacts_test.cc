// SPDX-License-Identifier: Apache-2.0
// The randomised contacts: reproducible from the seed, every shape drawn,
// quiet motion between the episodes, the profile the plant applies matching
// the ground truth; Table 2's profiles untouched by the push kind.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "sim_bus/disturbance.h"
#include "sim_bus/random_contacts.h"

namespace mrm::sim {
namespace {

DisturbanceProfile profile_of(const RandomContacts& r, uint64_t seed) {
  return DisturbanceProfile(r.contacts.handshakes, r.contacts.pulses, seed, r.contacts.pushes);
}

TEST(RandomContacts, SameSeedSameEventsOtherSeedOthers) {
  const RandomContactsSpec spec;
  const RandomContacts a = random_contacts(spec, 7), b = random_contacts(spec, 7),
                       c = random_contacts(spec, 8);
  ASSERT_EQ(a.episodes.size(), b.episodes.size());
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    EXPECT_EQ(a.episodes[i].onset_s, b.episodes[i].onset_s);
    EXPECT_EQ(a.episodes[i].peak_nm, b.episodes[i].peak_nm);
  }
  EXPECT_NE(a.episodes.front().onset_s, c.episodes.front().onset_s);
}

TEST(RandomContacts, EveryShapeQuietBetweenTruthMatchesTheTorque) {
  RandomContactsSpec spec;
  std::set<std::string> shapes;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const RandomContacts r = random_contacts(spec, seed);
    ASSERT_FALSE(r.episodes.empty());
    EXPECT_GE(r.episodes.front().onset_s, spec.first_s);
    EXPECT_LE(r.episodes.back().end_s, spec.duration_s - spec.tail_s);
    for (size_t i = 0; i < r.episodes.size(); ++i) {
      const TruthEpisode& e = r.episodes[i];
      shapes.insert(e.shape);
      EXPECT_GT(e.end_s, e.onset_s);
      if (i > 0) {
        // Taps of a burst are 1-2 s apart, other episodes at least quiet_min_s.
        const double gap = e.onset_s - r.episodes[i - 1].end_s;
        EXPECT_GE(gap, std::string(e.shape) == "burst-tap" ? 0.9 : spec.quiet_min_s) << seed;
      }
    }
    // The torque is zero between the episodes and reaches near the peak inside.
    const DisturbanceProfile d = profile_of(r, seed);
    for (double t = 0.0; t < spec.duration_s; t += 1e-3) {
      bool inside = false;
      for (const TruthEpisode& e : r.episodes) inside = inside || (t >= e.onset_s && t <= e.end_s);
      if (!inside) {
        ASSERT_EQ(d(t), 0.0) << "seed " << seed << " t " << t;
      }
    }
    for (const TruthEpisode& e : r.episodes) {
      double peak = 0.0;
      for (double t = e.onset_s; t <= e.end_s; t += 1e-4) peak = std::max(peak, std::fabs(d(t)));
      EXPECT_LE(peak, e.peak_nm * (1.0 + 1e-9)) << e.shape;
      EXPECT_GE(peak, 0.45 * e.peak_nm) << e.shape;  // beating amplitudes from U[frac, 1]
    }
  }
  EXPECT_EQ(shapes, (std::set<std::string>{"tap", "burst-tap", "handshake", "beating", "push",
                                           "half-sine"}));
}

TEST(Disturbance, PushShapeAndTable2ProfilesUnchanged) {
  PushSpec p;
  p.start_s = 1.0;
  p.end_s = 5.0;
  p.ramp_s = 1.0;
  p.amplitude_nm = -0.5;
  HandshakeSpec h;
  h.start_s = 10.0;
  h.end_s = 18.0;
  PulseTrainSpec b;
  b.start_s = 20.0;
  b.end_s = 30.0;
  b.amplitude_min_frac = 0.5;
  const DisturbanceProfile with({h}, {b}, 33, {p}), without({h}, {b}, 33);
  EXPECT_DOUBLE_EQ(with(3.0), -0.5);   // held
  EXPECT_DOUBLE_EQ(with(1.5), -0.25);  // smoothstep(0.5)
  EXPECT_DOUBLE_EQ(with(0.99), 0.0);
  for (double t = 6.0; t < 31.0; t += 1e-3) ASSERT_EQ(with(t), without(t)) << t;
}

}  // namespace
}  // namespace mrm::sim
