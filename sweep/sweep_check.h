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
// An ADRC run with a joint-module fault FAILs. Where baseline-sgn faulted its
// figures are those of a stopped joint: the comparison (b, c) is VOID and is
// made instead against the best other baseline that did not fault (the one
// with the smallest max|e|: baseline-sat); where every baseline faulted, over
// the window before the fault, ADRC's and the longest-running baseline's
// reruns in the summary's before_fault (before_fault.h); a VOID with neither
// FAILs (nothing compared is not acceptance). ADRC's own criteria (a), (d)
// always take its whole run.
//
// Known failures (config/family/known_failures.txt, known_failures.h): a FAIL
// listed there, with its figure, ceiling and reason, is reported KNOWN and
// does not fail the check while its figure stays under the ceiling; above it,
// or listed against another baseline than the one compared, it FAILs; a listed
// line that now PASSes fails it too ("stale"), so the list stays exact. Only
// a baseline's failure can be listed (the loader refuses one excusing ADRC).
// A baseline's run line (every baseline faulted before the comparison's
// minimum window) makes that (bench, situation)'s VOIDs without a comparison
// KNOWN; it is stale once a baseline is compared or runs past its ceiling.
// Members the sweep left out (the summary's left_out: --exclude-file,
// --only-file) are printed as LEFT OUT; their known lines are not checked.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mrm::lab {

struct CheckOptions {
  double osc_bound_rad_s = 2e-3;
  double ratio_min = 3.0;         // the (b); also the closed-loop test's bound
  double reference_factor = 2.0;  // the (d)
  std::string reference;          // a bench path; empty: the summary's reference bench
  std::string known_failures;     // a file of known failures (known_failures.h)
};

struct CheckOutcome {
  int pass = 0, fail = 0;  // fail: every FAIL line, VOID ones without a comparison included
  int voided = 0;          // comparisons where baseline-sgn faulted
  int void_compared = 0;   // of those, made against another baseline that did not fault
  int void_known = 0;      // of the others, KNOWN by a baseline's run line (every baseline faulted)
  int known = 0;           // FAILs listed as known failures, under their ceilings (void_known too)
  int stale = 0;           // listed known failures that now pass or did not run (in fail)
  std::string report;      // one line per criterion and (bench, situation, joint), then totals
  bool accepted() const { return fail == 0; }
};

// False with *error (naming the file, key or flag) when the summary cannot be
// checked: no ADRC or baseline-sgn runs, the reference not among its benches.
bool check_summary(const nlohmann::json& summary, const CheckOptions& options, CheckOutcome* out,
                   std::string* error);

// Loads a summary.json and checks it: prints the report to stdout and
// returns 0 (no FAIL), 1 (a FAIL) or 2 (cannot check: message on stderr).
int check_summary_file(const std::string& path, const CheckOptions& options);

}  // namespace mrm::lab
