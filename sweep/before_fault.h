// SPDX-License-Identifier: Apache-2.0
// Where every baseline of a (bench, situation) faulted, the comparison with
// ADRC (sweep_check.h's b1, b2, c) is made over the window before the fault:
// the baseline that ran longest before its first fault and ADRC, both rerun
// from the start over [0, t_fault - 10 ms) (the runs are deterministic, so a
// rerun is the full run's beginning, bit for bit). Until it faulted the
// baseline was a running controller; after, its figures are a stopped joint's.
#pragma once

#include <vector>

#include "sweep/sweep_summary.h"

namespace mrm::lab {

// The reruns (duration_s set) for the runs of a sweep; none where a baseline
// ran without a fault, or where the window would be shorter than min_window_s.
std::vector<SweepRun> before_fault_runs(const std::vector<SweepRun>& runs, double min_window_s);

}  // namespace mrm::lab
