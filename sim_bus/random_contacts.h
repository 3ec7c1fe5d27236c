// SPDX-License-Identifier: Apache-2.0
// Randomised human contacts for the interaction evaluation (mrm-lab
// interaction): from a seed, a sequence of events at other times and of other
// shapes than Table 2's, each with its ground truth (class, onset, end, peak),
// and stretches of quiet motion between them for the false alarms. The
// shapes: single taps and bursts of taps (half-sines of 15-80 ms), handshakes
// of varied length, frequency and ramp, beating trains of varied interval and
// count, and two shapes outside the three classes: a slow push and a wide
// half-sine (truth class kOther: a contact to detect, no class to match).
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/util/named_enum.h"
#include "sim_bus/bench_config.h"

namespace mrm::sim {

#define MRM_TRUTH_CLASSES(C) \
  C(kTap, "tap")             \
  C(kHandshake, "handshake") \
  C(kBeating, "beating")     \
  C(kOther, "other")
MRM_NAMED_ENUM(TruthClass, MRM_TRUTH_CLASSES)

// What a human did: one episode of contact, before the joint's gain.
struct TruthEpisode {
  TruthClass cls = TruthClass::kTap;
  const char* shape = "";  // tap | burst-tap | handshake | beating | push | half-sine
  double onset_s = 0.0, end_s = 0.0;
  double peak_nm = 0.0;  // largest |torque| of the episode
};

// The generator's ranges (the evaluation's, stated in docs/interaction.md).
struct RandomContactsSpec {
  double duration_s = 120.0;
  double first_s = 6.0;                         // no event before (the law's start-up)
  double quiet_min_s = 4.0, quiet_max_s = 9.0;  // quiet motion between episodes
  double tail_s = 3.0;                          // none ends later than duration - tail
};

struct RandomContacts {
  Contacts contacts;
  std::vector<TruthEpisode> episodes;  // by onset
};

// The same spec and seed give the same events on every platform.
RandomContacts random_contacts(const RandomContactsSpec& spec, uint64_t seed);

}  // namespace mrm::sim
