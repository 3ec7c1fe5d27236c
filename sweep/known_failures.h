// SPDX-License-Identifier: Apache-2.0
// The module family's known failures (config/family/known_failures.txt): the
// baselines' failures that are understood, each with its measured figure, a
// ceiling it must stay under and its reason:
//   bench situation joint criterion baseline figure<=ceiling  # reason
//   j2_heavy_fric_high delighting 1 (b2) baseline-sgn 1.83<=2.2  # why
// The figure is the criterion's excess, the factor by which it misses its
// bound (> 1; `excess` in the check's report), so the ceiling says how far a
// known failure may go. Only a baseline's failure can be listed: the loader
// refuses a line naming adrc, and a line on a criterion that only ADRC can
// fail (the run's faults, (a), (d): ADRC's own figures; (b1), (c): they fail
// only when the baseline does better than ADRC). What remains is (b2), the
// torque TV ratio, which a baseline fails by not tracking (a stalled joint's
// torque varies little).
// A baseline's run line says that every baseline faulted in a (bench,
// situation) too early to be compared with ADRC even before its fault:
//   bench situation 0 run baseline figure<=ceiling  # reason
//   j4_mixed_fric sadness 0 run baseline-sat 0.222<=10  # why
// The figure is the longest time a baseline ran before its first fault (s;
// the line names that baseline), the ceiling the before-fault comparison's
// minimum window (s). It turns that (bench, situation)'s VOIDs without a
// comparison into KNOWN, never PASS; it goes stale (the check fails) once a
// baseline runs past the ceiling or is compared. A run line naming adrc is
// refused: ADRC's fault is never known.
#pragma once

#include <map>
#include <string>
#include <tuple>

namespace mrm::lab {

struct KnownFailure {
  std::string baseline;  // the controller the comparison is made against
  double figure = 0;     // as measured when listed
  double ceiling = 0;    // the check fails above it
  std::string reason;
  int line = 0;  // in the file, for messages
};

// (bench, situation, joint, criterion)
using KnownKey = std::tuple<std::string, std::string, int, std::string>;
using KnownFailures = std::map<KnownKey, KnownFailure>;

// True when a known failure may be listed for `criterion` (a baseline can fail
// it); else false with *why.
bool baseline_may_fail(const std::string& criterion, std::string* why);

// Reads path (empty: none). Blank lines and lines starting with # are
// skipped. False with *error naming the file and line on a malformed line, a
// line that would excuse ADRC, or a line listed twice.
bool load_known_failures(const std::string& path, KnownFailures* out, std::string* error);

}  // namespace mrm::lab
