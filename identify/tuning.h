// SPDX-License-Identifier: Apache-2.0
// The gains of an identified module: the ESO bandwidth omega0 and the robust
// terms, from the loop analysis over the module's declared range
// (FamilyRange: carried inertia 0..60 Im gamma^2, friction estimates off by
// 30 %) in every condition.
//  - Margins (loop_analysis/closed_loop_model.h): spectral radius <=
//    kMaxSpectralRadius, damping >= kMinDamping at every point.
//  - Noise (loop_analysis/noise_gain.h, with the encoder's and torque
//    sensor's noise the identification measured): the law's velocity ripple
//    within the friction compensation's sign window (2 sigma <=
//    friction_v_eps_rad_s: the noise alone does not flip the Coulomb term),
//    and no more torque ripple than a lower bandwidth gives: omega0 is the
//    bandwidth of least noise torque variation over those that keep the
//    margins and the velocity bound. Below it the velocity feedback's own
//    noise grows; above it the wider observer passes the encoder's noise on
//    to the torque (its variation grows as a power of omega0 past the knee).
//  - Robust terms: rho_f covers the unmodelled ripple the fit found, rho_n
//    the 95 % intervals of the friction estimates; neither goes below the
//    conditions file's own (friction drifts with temperature, which one
//    trace does not see).
// The firmware's own rules (check_controller_params) pass on the result, or
// it is refused.
#pragma once

#include <string>
#include <vector>

#include "firmware/control/joint_params.h"
#include "identify/identify_joint.h"
#include "loop_analysis/closed_loop_model.h"
#include "loop_analysis/noise_gain.h"

namespace mrm::identify {

struct JointMargin {
  int joint = 0;  // 1-based
  std::string condition;
  analysis::WorstCase worst;
  analysis::NoiseGain noise;  // the worst over the range (zero when no noise is known)
};

struct Tuning {
  bool ok = false;
  std::string error;
  double omega0 = 0.0;       // rad/s, every joint and condition
  double next_omega0 = 0.0;  // the next step up (0: none tried)
  std::string next_fails;    // what it loses or costs there
  double rho_f = 0.0, rho_n = 0.0;
  std::vector<JointMargin> margins;  // at omega0
};

// Every joint's gains of every condition (arm.control), with the estimates
// already in them; the identifications (one per joint) give the sensors'
// noise and the robust terms' sizes.
using Conditions = std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>;
Tuning tune(const Conditions& conditions, const std::vector<JointIdentification>& identified);

// The margins of a set of gains as they are (the check of a hand-written
// conditions file), and the noise figures when `identified` gives the
// sensors: "" when every joint keeps the margins and the velocity bound,
// else what fails.
std::string margins_of(const Conditions& conditions,
                       const std::vector<JointIdentification>& identified,
                       std::vector<JointMargin>* margins);

}  // namespace mrm::identify
