// SPDX-License-Identifier: Apache-2.0
// The scoring on synthetic series whose answers are known by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "interaction_eval/scoring.h"

namespace mrm::eval {
namespace {

using sim::TruthClass;
using sim::TruthEpisode;

TruthEpisode truth(TruthClass c, double on, double end) { return {c, "", on, end, 1.0}; }
Detected det(double on, double end, Predicted p) { return {on, end, p, 1.0}; }

TEST(Scoring, KnownAnswer) {
  const ScoringWindows w;  // settle 5, early 0.05, late 0.5, release 2
  const std::vector<TruthEpisode> t = {
      truth(TruthClass::kTap, 10.0, 10.03),       // detected 12 ms late, as a tap
      truth(TruthClass::kHandshake, 20.0, 26.0),  // detected in two pieces, as a handshake
      truth(TruthClass::kBeating, 40.0, 50.0),    // detected as taps (the longest piece wins)
      truth(TruthClass::kTap, 70.0, 70.02),       // missed
      truth(TruthClass::kOther, 80.0, 83.0),      // a push, detected as a handshake
  };
  const std::vector<Detected> d = {
      det(2.0, 2.5, Predicted::kTap),  // before settle: ignored
      det(10.012, 10.1, Predicted::kTap),     det(20.1, 22.0, Predicted::kHandshake),
      det(22.5, 26.0, Predicted::kHandshake),  // a fragment
      det(40.03, 40.1, Predicted::kTap),      det(40.4, 49.0, Predicted::kBeating),
      det(27.5, 27.6, Predicted::kTap),  // 1.5 s after the handshake's end: a re-trigger
      det(30.0, 30.2, Predicted::kTap),  // quiet motion: a false alarm
      det(80.2, 82.0, Predicted::kHandshake), det(95.0, 95.1, Predicted::kNone),  // a false alarm
  };
  const Score s = score_joint(t, d, 100.0, w);
  EXPECT_EQ(s.events, 5u);
  EXPECT_EQ(s.detected, 4u);
  EXPECT_DOUBLE_EQ(s.detection_rate(), 0.8);
  EXPECT_EQ(s.missed_by_class[static_cast<int>(TruthClass::kTap)], 1u);
  EXPECT_EQ(s.fragments, 2u);  // the handshake's second piece, the beating's second
  EXPECT_EQ(s.retriggers, 1u);
  EXPECT_EQ(s.false_alarms, 2u);
  // Quiet: 95 s after settle minus the busy windows [t-0.05, end+2]:
  // 2.08 + 8.05 + 12.05 + 2.07 + 5.05 = 29.3 s.
  EXPECT_NEAR(s.quiet_s, 95.0 - 29.3, 1e-9);
  EXPECT_NEAR(s.false_alarms_per_hour(), 2.0 / ((95.0 - 29.3) / 3600.0), 1e-9);
  ASSERT_EQ(s.latencies_s.size(), 4u);
  EXPECT_NEAR(s.latencies_s[0], 0.012, 1e-12);
  EXPECT_NEAR(s.latencies_s[1], 0.1, 1e-12);
  EXPECT_NEAR(s.latencies_s[2], 0.03, 1e-12);
  EXPECT_NEAR(s.latencies_s[3], 0.2, 1e-12);
  EXPECT_NEAR(s.latency_quantile(0.5), 0.5 * (0.03 + 0.1), 1e-12);
  const auto& m = s.confusion;
  EXPECT_EQ(m[static_cast<int>(TruthClass::kTap)][static_cast<int>(Predicted::kTap)], 1u);
  EXPECT_EQ(m[static_cast<int>(TruthClass::kHandshake)][static_cast<int>(Predicted::kHandshake)],
            1u);
  EXPECT_EQ(m[static_cast<int>(TruthClass::kBeating)][static_cast<int>(Predicted::kBeating)], 1u);
  EXPECT_EQ(m[static_cast<int>(TruthClass::kOther)][static_cast<int>(Predicted::kHandshake)], 1u);
  // Three detected episodes of the three classes, all right; "other" is not counted.
  EXPECT_DOUBLE_EQ(s.classification_accuracy(), 1.0);
}

TEST(Scoring, WrongClassAndDetectionBeforeOnset) {
  const ScoringWindows w;
  const std::vector<TruthEpisode> t = {truth(TruthClass::kTap, 10.0, 10.03),
                                       truth(TruthClass::kBeating, 20.0, 30.0)};
  // The tap's detection begins 20 ms early (noise): latency 0. The beating is
  // called a handshake. A detection 0.1 s before the tap is outside early_s:
  // a false alarm, though its episode runs into the tap.
  const std::vector<Detected> d = {det(9.9, 10.1, Predicted::kTap),
                                   det(9.98, 10.1, Predicted::kTap),
                                   det(20.02, 30.0, Predicted::kHandshake)};
  const Score s = score_joint(t, d, 60.0, w);
  EXPECT_EQ(s.detected, 2u);
  EXPECT_EQ(s.false_alarms, 1u);
  EXPECT_DOUBLE_EQ(s.latencies_s[0], 0.0);
  EXPECT_DOUBLE_EQ(s.classification_accuracy(), 0.5);
}

TEST(Scoring, EmptyAndMerge) {
  const ScoringWindows w;
  const Score none = score_joint({}, {}, 3605.0, w);
  EXPECT_EQ(none.events, 0u);
  EXPECT_DOUBLE_EQ(none.quiet_s, 3600.0);
  EXPECT_DOUBLE_EQ(none.false_alarms_per_hour(), 0.0);
  EXPECT_TRUE(std::isnan(none.latency_quantile(0.5)));
  Score a = score_joint({}, {det(100.0, 100.1, Predicted::kTap)}, 3605.0, w);
  EXPECT_EQ(a.false_alarms, 1u);
  a.merge(none);
  EXPECT_DOUBLE_EQ(a.quiet_s, 7200.0);
  EXPECT_DOUBLE_EQ(a.false_alarms_per_hour(), 0.5);
}

TEST(EpisodeTracker, MergesGapsAndKeepsTheLastClass) {
  EpisodeTracker tr(0.2, Predicted::kNone);
  const double h = 0.001;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * h;
    // Active 1.0-1.5 s and 1.6-2.0 s (one episode: the gap is 0.1 s), then 2.5-2.6 s.
    const bool on = (t >= 1.0 && t < 1.5) || (t >= 1.6 && t < 2.0) || (t >= 2.5 && t < 2.6);
    const Predicted c = t < 1.8 ? Predicted::kTap : Predicted::kHandshake;
    tr.add(t, on, on && t > 1.2 && t < 2.2 ? c : Predicted::kNone, on ? t : 0.0);
  }
  tr.finish(3.0);
  ASSERT_EQ(tr.episodes().size(), 2u);
  EXPECT_NEAR(tr.episodes()[0].onset_s, 1.0, 1e-9);
  EXPECT_NEAR(tr.episodes()[0].end_s, 1.999, 1e-9);
  EXPECT_EQ(tr.episodes()[0].cls, Predicted::kHandshake);
  EXPECT_NEAR(tr.episodes()[0].peak_nm, 1.999, 1e-9);
  EXPECT_EQ(tr.episodes()[1].cls, Predicted::kNone);  // never named
}

}  // namespace
}  // namespace mrm::eval
