// SPDX-License-Identifier: Apache-2.0
#include "interaction_eval/scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrm::eval {

void Score::merge(const Score& o) {
  events += o.events;
  detected += o.detected;
  for (int c = 0; c < kTruthCount; ++c) {
    events_by_class[c] += o.events_by_class[c];
    detected_by_class[c] += o.detected_by_class[c];
    missed_by_class[c] += o.missed_by_class[c];
    for (int p = 0; p < kPredictedCount; ++p) confusion[c][p] += o.confusion[c][p];
  }
  latencies_s.insert(latencies_s.end(), o.latencies_s.begin(), o.latencies_s.end());
  false_alarms += o.false_alarms;
  retriggers += o.retriggers;
  fragments += o.fragments;
  quiet_s += o.quiet_s;
}

double Score::detection_rate() const {
  return events ? static_cast<double>(detected) / static_cast<double>(events) : 0.0;
}

double Score::false_alarms_per_hour() const {
  return quiet_s > 0 ? static_cast<double>(false_alarms) / (quiet_s / 3600.0) : 0.0;
}

double Score::classification_accuracy() const {
  // The three classes' rows: tap, handshake, beating, predicted alike.
  const Predicted same[3] = {Predicted::kTap, Predicted::kHandshake, Predicted::kBeating};
  uint64_t right = 0, all = 0;
  for (int c = 0; c < 3; ++c) {
    for (int p = 0; p < kPredictedCount; ++p) all += confusion[c][p];
    right += confusion[c][static_cast<int>(same[c])];
  }
  return all ? static_cast<double>(right) / static_cast<double>(all) : 0.0;
}

double Score::latency_quantile(double p) const {
  if (latencies_s.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v = latencies_s;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

namespace {

// Length of the union of [a, b] intervals clipped to [lo, hi].
double covered(std::vector<std::pair<double, double>> iv, double lo, double hi) {
  std::sort(iv.begin(), iv.end());
  double total = 0.0, cur_a = 0.0, cur_b = -1.0;
  bool open = false;
  for (auto [a, b] : iv) {
    a = std::max(a, lo);
    b = std::min(b, hi);
    if (b <= a) continue;
    if (open && a <= cur_b) {
      cur_b = std::max(cur_b, b);
      continue;
    }
    if (open) total += cur_b - cur_a;
    cur_a = a;
    cur_b = b;
    open = true;
  }
  if (open) total += cur_b - cur_a;
  return total;
}

}  // namespace

Score score_joint(const std::vector<sim::TruthEpisode>& truth, const std::vector<Detected>& det,
                  double run_s, const ScoringWindows& w) {
  Score s;
  std::vector<bool> used(det.size(), false);
  std::vector<std::pair<double, double>> busy;
  for (const sim::TruthEpisode& e : truth) {
    const int c = static_cast<int>(e.cls);
    ++s.events;
    ++s.events_by_class[c];
    busy.emplace_back(e.onset_s - w.early_s, e.end_s + w.release_s);
    int longest = -1, matches = 0;
    double first_onset = 0.0;
    for (size_t k = 0; k < det.size(); ++k) {
      const Detected& d = det[k];
      if (d.onset_s < e.onset_s - w.early_s || d.onset_s > e.end_s + w.late_s) continue;
      if (used[k]) continue;  // an earlier episode's
      used[k] = true;
      if (matches++ == 0) first_onset = d.onset_s;
      if (longest < 0 || d.end_s - d.onset_s > det[longest].end_s - det[longest].onset_s)
        longest = static_cast<int>(k);
    }
    if (matches == 0) {
      ++s.missed_by_class[c];
      continue;
    }
    ++s.detected;
    ++s.detected_by_class[c];
    s.fragments += static_cast<uint64_t>(matches - 1);
    s.latencies_s.push_back(std::max(0.0, first_onset - e.onset_s));
    ++s.confusion[c][static_cast<int>(det[longest].cls)];
  }
  for (size_t k = 0; k < det.size(); ++k) {
    if (used[k] || det[k].onset_s < w.settle_s) continue;
    bool recovering = false;
    for (const auto& [a, b] : busy)
      recovering = recovering || (det[k].onset_s >= a && det[k].onset_s <= b);
    if (recovering)
      ++s.retriggers;
    else
      ++s.false_alarms;
  }
  s.quiet_s = std::max(0.0, run_s - w.settle_s) - covered(busy, w.settle_s, run_s);
  return s;
}

}  // namespace mrm::eval
