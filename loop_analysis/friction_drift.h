// SPDX-License-Identifier: Apache-2.0
// The linearised loop (closed_loop_model.h) over the friction drift range
// (docs/loop-analysis.md, "Friction that drifts"): the true friction sigma x
// the module's estimates, sigma from lo to hi, with the Stribeck coefficient
// scaled too or not; the law's friction-scale estimate converged (sigma) or
// lagging a drift by +-lag, clipped to its projection and applied through its
// band (firmware/control/friction_scale_observer.h); the carried inertias
// and velocities of the family grid.
//
// Not on the real-time path: analysis and validation only (it allocates).
#pragma once

#include <vector>

#include "loop_analysis/closed_loop_model.h"

namespace mrm::analysis {

struct DriftRange {
  double lo = 0.5, hi = 1.6;        // true friction / estimates
  double lag = 0.1;                 // the estimate's error while the friction drifts
  double max_inertia_ratio = 60.0;  // as FamilyRange
};

std::vector<LoopPoint> drift_grid(const control::JointControlParams& p, const DriftRange& r);
WorstCase drift_worst_case(const control::JointControlParams& p, const DriftRange& r);

}  // namespace mrm::analysis
