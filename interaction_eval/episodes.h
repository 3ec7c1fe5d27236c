// SPDX-License-Identifier: Apache-2.0
// Detected contact episodes, as the evaluation scores them: from a detector's
// per-cycle "in contact" flag, an episode from the first cycle it is set to
// the cycle it has stayed clear for merge_gap_s (a handshake's zero crossings
// do not split it), with the class the detector gave it.
#pragma once

#include <cstdint>
#include <vector>

namespace mrm::eval {

// The classes a detector may give (the monitor's: firmware/interaction), and
// kUnclassified for a detector that only detects (the baseline).
enum class Predicted : uint8_t { kNone, kTap, kHandshake, kBeating, kUnclassified };
constexpr int kPredictedCount = 5;
const char* to_string(Predicted p) noexcept;

struct Detected {
  double onset_s = 0.0, end_s = 0.0;
  Predicted cls = Predicted::kUnclassified;
  double peak_nm = 0.0;
};

class EpisodeTracker {
 public:
  // unnamed: the class of an episode the detector never names (kNone for a
  // classifier, kUnclassified for a detector that only detects).
  EpisodeTracker(double merge_gap_s, Predicted unnamed) : gap_(merge_gap_s), unnamed_(unnamed) {}
  // One cycle: whether the detector is in contact at t, the class it gives
  // the episode now (the last one given before it ends is kept) and |torque|.
  void add(double t, bool active, Predicted cls, double magnitude_nm);
  // Closes an open episode at t.
  void finish(double t);
  const std::vector<Detected>& episodes() const { return done_; }

 private:
  double gap_;
  Predicted unnamed_;
  bool open_ = false;
  double last_active_s_ = 0.0;
  Detected cur_;
  std::vector<Detected> done_;
};

}  // namespace mrm::eval
