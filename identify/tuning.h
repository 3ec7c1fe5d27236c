// SPDX-License-Identifier: Apache-2.0
// The gains of an identified module: the largest ESO bandwidth omega0 that
// keeps the loop analysis's stated margins (loop_analysis/closed_loop_model.h:
// spectral radius <= kMaxSpectralRadius, damping >= kMinDamping) over the
// module's declared range (FamilyRange: carried inertia 0..60 Im gamma^2,
// friction estimates off by 30 %) in every condition, and robust terms sized
// from the identification: rho_f covers the unmodelled ripple it found,
// rho_n the 95 % intervals of the friction estimates plus a drift of
// kDriftShare of fc + fs (friction moves with temperature). The firmware's
// own rules (check_controller_params) and the family check
// (bench_config/family_check.h) pass on the result, or it is refused.
#pragma once

#include <string>
#include <vector>

#include "firmware/control/joint_params.h"
#include "identify/identify_joint.h"
#include "loop_analysis/closed_loop_model.h"

namespace mrm::identify {

struct JointMargin {
  int joint = 0;  // 1-based
  std::string condition;
  analysis::WorstCase worst;
};

struct Tuning {
  bool ok = false;
  std::string error;
  double omega0 = 0.0;       // rad/s, every joint and condition
  double next_omega0 = 0.0;  // the next step up, which loses a margin (0: none tried)
  std::string next_fails;    // what it loses, where
  double rho_f = 0.0, rho_n = 0.0;
  std::vector<JointMargin> margins;  // at omega0
};

// Every joint's gains of every condition (arm.control), with the estimates
// already in them; the identifications give the robust terms' sizes (empty:
// keep the gains' own robust terms, only check).
Tuning tune(
    const std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>& conditions,
    const std::vector<JointIdentification>& identified, bool search_omega0);

// The margins of a set of gains as they are (the check of a hand-written
// conditions file): "" when every joint keeps them, else what fails.
std::string margins_of(
    const std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>& conditions,
    std::vector<JointMargin>* margins);

}  // namespace mrm::identify
