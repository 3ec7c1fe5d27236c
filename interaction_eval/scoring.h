// SPDX-License-Identifier: Apache-2.0
// Scoring a detector: the ground-truth episodes of a run (sim_bus/
// random_contacts.h) against the episodes it detected, per joint.
//  - A truth episode is detected when a detected episode begins within
//    [onset - early_s, end + late_s]; its onset latency is the first such
//    beginning minus the truth onset (0 when earlier), its class the class
//    of the longest of them.
//  - Quiet motion is the time from settle_s to the run's end outside every
//    [onset - early_s, end + release_s]; a detected episode that matches no
//    truth episode and begins in quiet motion is a false alarm. One that
//    begins between end + late_s and end + release_s (a re-trigger while the
//    joint recovers) is counted apart, as is every further detection of a
//    truth episode (a fragment): neither is a false alarm nor quiet time.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "interaction_eval/episodes.h"
#include "sim_bus/random_contacts.h"

namespace mrm::eval {

constexpr int kTruthCount = 4;  // sim::TruthClass

// The windows above, in seconds.
struct ScoringWindows {
  double settle_s = 5.0, early_s = 0.05, late_s = 0.5, release_s = 2.0;
};

struct Score {
  uint64_t events = 0, detected = 0;
  std::array<uint64_t, kTruthCount> events_by_class{}, detected_by_class{};
  // confusion[truth][predicted]; a missed episode is in column kNone's place
  // of `missed_by_class`, not in the matrix.
  std::array<std::array<uint64_t, kPredictedCount>, kTruthCount> confusion{};
  std::array<uint64_t, kTruthCount> missed_by_class{};
  std::vector<double> latencies_s;
  uint64_t false_alarms = 0, retriggers = 0, fragments = 0;
  double quiet_s = 0.0;

  void merge(const Score& o);
  double detection_rate() const;
  double false_alarms_per_hour() const;
  // Correct class among the detected tap, handshake and beating episodes.
  double classification_accuracy() const;
  double latency_quantile(double p) const;  // NaN without latencies
};

// One joint of one run: truth (already scaled to what this joint feels;
// episodes it does not feel left out), what it detected, the run's length.
Score score_joint(const std::vector<sim::TruthEpisode>& truth, const std::vector<Detected>& det,
                  double run_s, const ScoringWindows& w);

}  // namespace mrm::eval
