// SPDX-License-Identifier: Apache-2.0
// The interaction evaluation's runs (mrm-lab interaction): every case of
// member x situation x disturbance mode x seed in-process (the lock-step
// runner), the situation's trajectories with randomised contacts instead of
// Table 2's (sim_bus/random_contacts.h), each joint's contact monitor
// (firmware/interaction, read from the per-cycle record) and the momentum-
// observer baseline on the same run, both scored against the ground truth.
//
// Modes: a member's contact acts with its share s of the human torque on the
// link: mode A at disturbance_gain s, mode B (in the motor equation) at s /
// gear_ratio, the family's convention (config/family/family.yaml). The
// baseline's threshold is set per member, situation and joint from a
// contact-free run of its own seed: threshold_factor x the largest |r| there.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "interaction_eval/momentum_observer.h"
#include "interaction_eval/scoring.h"
#include "sim_bus/bench_config.h"
#include "sim_bus/random_contacts.h"

namespace mrm::eval {

struct EvalOptions {
  double duration_s = 120.0;
  uint64_t first_seed = 1, seeds = 20;
  bool yield = false;             // the joints' yielding policy on (interaction.yield_enable)
  double calibration_s = 30.0;    // the baseline's contact-free run
  double threshold_factor = 1.5;  // its threshold over that run's largest |r|
  double baseline_merge_s = 0.8;  // quiet this long ends a baseline episode (the monitor's gap_s)
  MomentumObserverParams observer;
  ScoringWindows windows;
  // Called before each run with its label and the share of the runs done.
  std::function<void(const std::string& label, double done)> progress;
};

struct EvalCase {
  std::string member;  // the bench's name (file stem)
  const sim::BenchConfig* bench = nullptr;
  std::string situation;
  sim::DisturbanceMode mode = sim::DisturbanceMode::kA;
  uint64_t seed = 1;
};

// What yielding changed, per beating episode and joint (with yielding on).
struct BeatingYield {
  double peak_sensed_nm = 0.0;  // largest |tau_s - tau_s at onset| in the episode
  double peak_motor_nm = 0.0;   // largest |tau_m - tau_m at onset| (motor side)
  double recovery_s =
      -1.0;  // episode end until |e| stays within the bound for 1 s (< 0: not before the next)
};

struct CaseResult {
  EvalCase c;
  Score monitor, baseline;
  std::vector<sim::TruthEpisode> truth;
  double simulated_s = 0.0, wall_s = 0.0;
  int joints = 0;
  std::vector<double> quiet_max_e_rad;  // per joint: max |e| in quiet motion (the bound)
  std::vector<BeatingYield> beating;    // every beating episode of every joint
  bool ok = true;
  std::string error;
};

// The contact share of joint i of a bench (disturbance_gain in link terms).
double contact_share(const sim::BenchConfig& b, int joint);
// A copy of the bench for a case: the mode, the gains for it, the random
// contacts in place of the situation's, the duration, yielding on or off.
sim::BenchConfig case_bench(const EvalCase& c, const EvalOptions& o, sim::RandomContacts* rc);
// The random contacts' seed of a case: the same events for every member and mode.
uint64_t contact_seed(const std::string& situation, uint64_t seed);

// The baseline's per-joint thresholds of a member and situation.
std::vector<double> baseline_thresholds(const sim::BenchConfig& bench, const std::string& situation,
                                        const EvalOptions& o, std::string* error);

// bound: per joint, the |e| the recovery after a beating is measured against
// (nullptr: this run's own quiet max |e|; mrm-lab passes the yield-off run's).
CaseResult run_case(const EvalCase& c, const std::vector<double>& thresholds, const EvalOptions& o,
                    const std::vector<double>* bound = nullptr);

}  // namespace mrm::eval
