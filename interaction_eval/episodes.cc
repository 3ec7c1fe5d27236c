// SPDX-License-Identifier: Apache-2.0
#include "interaction_eval/episodes.h"

#include <algorithm>
#include <cmath>

namespace mrm::eval {

const char* to_string(Predicted p) noexcept {
  switch (p) {
    case Predicted::kNone:
      return "none";
    case Predicted::kTap:
      return "tap";
    case Predicted::kHandshake:
      return "handshake";
    case Predicted::kBeating:
      return "beating";
    case Predicted::kUnclassified:
      return "unclassified";
  }
  return "unknown";
}

void EpisodeTracker::add(double t, bool active, Predicted cls, double magnitude_nm) {
  if (open_ && !active && t - last_active_s_ >= gap_) {
    cur_.end_s = last_active_s_;
    done_.push_back(cur_);
    open_ = false;
  }
  if (!active) return;
  if (!open_) {
    open_ = true;
    cur_ = Detected{};
    cur_.onset_s = t;
    cur_.cls = unnamed_;
  }
  last_active_s_ = t;
  if (cls != Predicted::kNone) cur_.cls = cls;
  cur_.peak_nm = std::max(cur_.peak_nm, std::fabs(magnitude_nm));
}

void EpisodeTracker::finish(double t) {
  if (!open_) return;
  cur_.end_s = std::min(t, last_active_s_);
  done_.push_back(cur_);
  open_ = false;
}

}  // namespace mrm::eval
