// SPDX-License-Identifier: Apache-2.0
// The module family's acceptance criteria ("modular robustness": the same
// controller and the same conditions.yaml gains on every arm a user can
// assemble), evaluated on a sweep's summary.json, per (bench, situation,
// joint):
//   (a) no sustained oscillation: ADRC osc_quiet_rms_rad_s (the largest 1 s
//       band power of ev above 5 Hz in windows clear of human-contact events:
//       a tap's own transient is not an oscillation) <= osc_bound_rad_s;
//   (b1) baseline-sgn / ADRC quiet max|ev| >= ratio_min; (b2) the same for torque TV;
//   (c) ADRC max|e| <= baseline-sgn max|e|;
//   (d) ADRC quiet max|ev| <= reference_factor x the reference bench's largest
//       ADRC quiet max|ev| (over its joints) in the same situation.
// An ADRC run with a joint-module fault FAILs; a comparison (b, c) with a
// baseline-sgn run that faulted is VOID: it shows nothing either way, so it
// is not acceptance either.
//
// Known failures (config/family/known_failures.txt): a FAIL that is listed
// there, with its reason, is reported KNOWN and does not fail the check; a
// listed line that now PASSes fails it ("stale"), so the list stays exact.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mrm::lab {

struct CheckOptions {
  double osc_bound_rad_s = 2e-3;
  double ratio_min = 3.0;         // the (b); also the closed-loop test's bound
  double reference_factor = 2.0;  // the (d)
  std::string reference;          // a bench path; empty: the summary's reference bench
  std::string known_failures;     // a file of "bench situation joint criterion  # reason"
};

struct CheckOutcome {
  int pass = 0, fail = 0;
  int voided = 0;      // compared against a faulted baseline-sgn run: not shown either way
  int known = 0;       // FAILs listed as known failures
  int stale = 0;       // listed known failures that now pass (counted in fail)
  std::string report;  // one line per criterion and (bench, situation, joint), then totals
  // VOID lines are reported (and counted) but do not fail: ADRC's own criteria
  // (a) and (d) still hold it to account on those runs.
  bool accepted() const { return fail == 0; }
};

// False with *error (naming the file, key or flag) when the summary cannot be
// checked: no ADRC or baseline-sgn runs, the reference not among its benches.
bool check_summary(const nlohmann::json& summary, const CheckOptions& options, CheckOutcome* out,
                   std::string* error);

// Loads a summary.json and checks it: prints the report to stdout and
// returns 0 (all PASS), 1 (a FAIL or VOID) or 2 (cannot check: message on stderr).
int check_summary_file(const std::string& path, const CheckOptions& options);

}  // namespace mrm::lab
