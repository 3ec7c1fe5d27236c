// SPDX-License-Identifier: Apache-2.0
#include "interaction_eval/evaluation.h"

#include <algorithm>
#include <cmath>

#include "sim_bus/lockstep_runner.h"

namespace mrm::eval {

namespace {

Predicted predicted_of(interaction::ContactClass k) {
  switch (k) {
    case interaction::ContactClass::kTap:
      return Predicted::kTap;
    case interaction::ContactClass::kHandshake:
      return Predicted::kHandshake;
    case interaction::ContactClass::kBeating:
      return Predicted::kBeating;
    default:
      return Predicted::kNone;
  }
}

// FNV-1a: a situation's name into the contacts' seed, the same on every platform.
uint64_t name_hash(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ULL;
  return h;
}

// The per-cycle series the yielding figures need, one joint.
struct Series {
  std::vector<float> e, tau_s, tau_m;
};

bool in_any(const std::vector<sim::TruthEpisode>& eps, double t, double before, double after) {
  for (const sim::TruthEpisode& e : eps) {
    if (t >= e.onset_s - before && t <= e.end_s + after) return true;
  }
  return false;
}

}  // namespace

double contact_share(const sim::BenchConfig& b, int joint) {
  const double g = b.plant.joints[joint].disturbance_gain;
  return b.plant.disturbance_mode == sim::DisturbanceMode::kB ? g * b.plant.joints[joint].gear_ratio
                                                              : g;
}

uint64_t contact_seed(const std::string& situation, uint64_t seed) {
  return name_hash(situation) ^ (seed * 0x9e3779b97f4a7c15ULL);
}

sim::BenchConfig case_bench(const EvalCase& c, const EvalOptions& o, sim::RandomContacts* rc) {
  sim::BenchConfig b = *c.bench;
  for (int i = 0; i < b.plant.n; ++i) {
    const double share = contact_share(*c.bench, i);
    b.plant.joints[i].disturbance_gain =
        c.mode == sim::DisturbanceMode::kB ? share / b.plant.joints[i].gear_ratio : share;
    b.joints[i].interaction.yield_enable = o.yield ? 1.0 : 0.0;
  }
  b.plant.disturbance_mode = c.mode;
  sim::RandomContactsSpec spec;
  spec.duration_s = o.duration_s;
  *rc = sim::random_contacts(spec, contact_seed(c.situation, c.seed));
  b.contacts[c.situation] = rc->contacts;
  b.situations.at(c.situation).duration_s = o.duration_s;
  return b;
}

std::vector<double> baseline_thresholds(const sim::BenchConfig& bench, const std::string& situation,
                                        const EvalOptions& o, std::string* error) {
  sim::BenchConfig b = bench;
  b.contacts[situation] = sim::Contacts{};  // no contact at all
  const sim::Situation& sit = b.situations.at(situation);
  const int n = b.plant.n;
  std::vector<MomentumObserver> obs;
  for (int i = 0; i < n; ++i) obs.emplace_back(b.control.at(sit.condition)[i], o.observer);
  std::vector<double> max_r(n, 0.0);
  sim::RunSpec spec;
  spec.bench = &b;
  spec.situation = &sit;
  spec.seed = 0x5eedULL + sit.seed;  // not an evaluation seed
  spec.duration_s = o.calibration_s;
  spec.on_record = [&](const sim::CycleRecord& rec) {
    for (int i = 0; i < n; ++i) {
      const sim::JointCycle& j = rec.joint[i];
      const double r = obs[i].step(j.encoder_rad, j.tau_sensor_nm, j.tau_nm);
      if (rec.t >= o.windows.settle_s) max_r[i] = std::max(max_r[i], std::fabs(r));
    }
  };
  const sim::RunResult res = sim::run_lockstep(spec);
  if (!res.ok) {
    *error = res.error;
    return {};
  }
  for (double& r : max_r) r *= o.threshold_factor;
  return max_r;
}

namespace {

// Joint i's beating episodes: the torques' rise over their value at the
// onset, and the time from the end until |e| stays within bound for 1 s
// (before the next episode's onset, else -1).
void beating_figures(const Series& s, const std::vector<sim::TruthEpisode>& eps, double h,
                     double bound, std::vector<BeatingYield>* out) {
  const size_t len = s.e.size();
  const size_t hold = static_cast<size_t>(std::llround(1.0 / h));
  for (size_t x = 0; x < eps.size(); ++x) {
    if (eps[x].cls != sim::TruthClass::kBeating) continue;
    const size_t k0 = std::min(len - 1, static_cast<size_t>(std::llround(eps[x].onset_s / h)));
    const size_t k1 = std::min(len - 1, static_cast<size_t>(std::llround(eps[x].end_s / h)));
    const size_t next =
        x + 1 < eps.size() ? static_cast<size_t>(std::llround(eps[x + 1].onset_s / h)) : len;
    BeatingYield y;
    for (size_t k = k0; k <= k1; ++k) {
      y.peak_sensed_nm = std::max(y.peak_sensed_nm, std::fabs(double{s.tau_s[k]} - s.tau_s[k0]));
      y.peak_motor_nm = std::max(y.peak_motor_nm, std::fabs(double{s.tau_m[k]} - s.tau_m[k0]));
    }
    size_t within = 0;  // cycles in a row within the bound
    for (size_t k = k1; k < std::min(next, len); ++k) {
      within = std::fabs(s.e[k]) <= bound ? within + 1 : 0;
      if (within >= hold) {
        y.recovery_s = static_cast<double>(k + 1 - hold - k1) * h;
        break;
      }
    }
    out->push_back(y);
  }
}

}  // namespace

CaseResult run_case(const EvalCase& c, const std::vector<double>& thr, const EvalOptions& o,
                    const std::vector<double>* bound_of) {
  CaseResult out;
  out.c = c;
  sim::RandomContacts rc;
  const sim::BenchConfig b = case_bench(c, o, &rc);
  const sim::Situation& sit = b.situations.at(c.situation);
  const int n = b.plant.n;
  out.joints = n;
  out.truth = rc.episodes;
  const double h = b.period_s;
  std::vector<MomentumObserver> obs;
  std::vector<EpisodeTracker> mon, base;
  std::vector<Series> series(n);
  for (int i = 0; i < n; ++i) {
    obs.emplace_back(b.control.at(sit.condition)[i], o.observer);
    mon.emplace_back(0.5 * h, Predicted::kNone);
    base.emplace_back(o.baseline_merge_s, Predicted::kUnclassified);
  }
  sim::RunSpec spec;
  spec.bench = &b;
  spec.situation = &sit;
  spec.seed = c.seed;
  spec.duration_s = o.duration_s;
  spec.on_record = [&](const sim::CycleRecord& rec) {
    for (int i = 0; i < n; ++i) {
      const sim::JointCycle& j = rec.joint[i];
      const interaction::ContactReport& rep = j.contact;
      mon[i].add(rec.t, rep.active, predicted_of(rep.klass), rep.torque_nm);
      const double r = obs[i].step(j.encoder_rad, j.tau_sensor_nm, j.tau_nm);
      base[i].add(rec.t, std::fabs(r) > thr[i], Predicted::kUnclassified, r);
      series[i].e.push_back(static_cast<float>(j.q - j.q_des));
      series[i].tau_s.push_back(static_cast<float>(j.tau_sensor_nm));
      series[i].tau_m.push_back(static_cast<float>(j.tau_nm));
    }
  };
  const sim::RunResult res = sim::run_lockstep(spec);
  out.ok = res.ok;
  out.error = res.error;
  out.simulated_s = res.simulated_s;
  out.wall_s = res.wall_s;
  if (!res.ok) return out;
  for (int i = 0; i < n; ++i) {
    mon[i].finish(res.simulated_s);
    base[i].finish(res.simulated_s);
    const double share = contact_share(*c.bench, i);
    std::vector<sim::TruthEpisode> truth;
    for (sim::TruthEpisode e : rc.episodes) {
      e.peak_nm *= share;
      if (share > 0.0) truth.push_back(e);
    }
    out.monitor.merge(score_joint(truth, mon[i].episodes(), res.simulated_s, o.windows));
    out.baseline.merge(score_joint(truth, base[i].episodes(), res.simulated_s, o.windows));
    // The tracking the law holds in quiet motion (clear of every episode by 3 s).
    const Series& s = series[i];
    double bound = 0.0;
    for (size_t k = 0; k < s.e.size(); ++k) {
      const double t = static_cast<double>(k) * h;  // the record's time
      if (t >= o.windows.settle_s && !in_any(rc.episodes, t, 0.05, 3.0))
        bound = std::max(bound, static_cast<double>(std::fabs(s.e[k])));
    }
    out.quiet_max_e_rad.push_back(bound);
    beating_figures(s, rc.episodes, h, bound_of ? (*bound_of)[i] : bound, &out.beating);
  }
  return out;
}

}  // namespace mrm::eval
