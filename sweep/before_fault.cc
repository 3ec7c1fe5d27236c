// SPDX-License-Identifier: Apache-2.0
#include "sweep/before_fault.h"

#include <cmath>
#include <map>
#include <utility>

namespace mrm::lab {

namespace {

uint64_t faults(const SweepRun& r) {
  uint64_t n = 0;
  for (const module::ModuleCounters& c : r.result.modules) n += c.faults;
  return n;
}

}  // namespace

std::vector<SweepRun> before_fault_runs(const std::vector<SweepRun>& runs, double min_window_s) {
  using control::ControllerKind;
  std::map<std::pair<size_t, std::string>, std::vector<const SweepRun*>> cases;
  std::vector<std::pair<size_t, std::string>> order;
  for (const SweepRun& r : runs) {
    const auto key = std::make_pair(r.bench, r.situation);
    if (!cases.count(key)) order.push_back(key);
    cases[key].push_back(&r);
  }
  std::vector<SweepRun> out;
  for (const auto& key : order) {
    const SweepRun* adrc = nullptr;
    const SweepRun* longest = nullptr;  // the baseline that ran longest before its fault
    bool sgn_faulted = false, healthy_baseline = false;
    for (const SweepRun* r : cases[key]) {
      if (r->controller == ControllerKind::kAdrc) {
        adrc = r;
        continue;
      }
      if (!r->result.ok || r->result.joints.empty()) continue;
      if (faults(*r) == 0) healthy_baseline = true;
      if (r->controller == ControllerKind::kBaselineSgn && faults(*r)) sgn_faulted = true;
      if (faults(*r) && (!longest || r->result.first_fault_s > longest->result.first_fault_s)) {
        longest = r;
      }
    }
    if (!adrc || !adrc->result.ok || !sgn_faulted || healthy_baseline || !longest) continue;
    const double window = std::floor((longest->result.first_fault_s - 0.01) * 1e3) / 1e3;
    if (window < min_window_s) continue;
    for (const SweepRun* r : {adrc, longest}) {
      SweepRun w;
      w.bench = r->bench;
      w.situation = r->situation;
      w.controller = r->controller;
      w.duration_s = window;
      out.push_back(w);
    }
  }
  return out;
}

}  // namespace mrm::lab
