// SPDX-License-Identifier: Apache-2.0
// What an identification run is, whoever drives it (mrm-lab identify
// in-process, mrm-master identify on a bus): its length for the user's
// settings, the refusal of limits too tight to excite the friction, each
// joint's outcome and how it is printed. No simulator here: the master is
// a deployed program.
#pragma once

#include <string>
#include <vector>

#include "firmware/control/joint_params.h"
#include "firmware/module/identification_params.h"
#include "firmware/protocol/enums.h"

namespace mrm::master {

struct JointOutcome {
  bool entered = false;  // the joint accepted the mode
  FaultCode fault = FaultCode::kNone;
  double fault_t = 0.0;
  double q_min = 0.0, q_max = 0.0;  // relative to the entry angle
  double tau_max = 0.0;             // the largest |command|
};

struct IdentifyRunResult {
  bool ok = true;
  std::string error;
  double duration_s = 0.0;
  std::vector<JointOutcome> joints;
};

// The excitation plan's length for an arm of `joints` (the same on every joint).
double identification_duration(int joints, const module::IdentificationParams& limits);

// "" when the limits can excite the friction and the inertia, else what is
// missing (named by the flag that sets it); `joints`: their motor limits.
std::string check_identification_limits(const std::vector<control::JointControlParams>& joints,
                                        const module::IdentificationParams& limits);

// The outcome on stdout (one line per joint and the trace) and what went
// wrong on stderr, as `prog`: the exit status, 0, or 1 when a joint refused
// the mode or left its limits.
int print_identification_outcome(const IdentifyRunResult& r,
                                 const module::IdentificationParams& limits,
                                 const std::string& trace_path, const char* prog);

}  // namespace mrm::master
