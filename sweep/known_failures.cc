// SPDX-License-Identifier: Apache-2.0
#include "sweep/known_failures.h"

#include <cmath>
#include <cstdio>

#include "firmware/control/joint_controller.h"
#include "sweep/listed_lines.h"

namespace mrm::lab {

namespace {

// Why only ADRC can fail `criterion` (every criterion of sweep_check.h): empty
// for the one a baseline can fail, null for a name that is no criterion.
const char* adrc_only(const std::string& criterion) {
  if (criterion == "run") {
    return "a run that faults or does not finish is ADRC's (a run line names the baseline "
           "that ran longest where every baseline faulted)";
  }
  if (criterion == "(a)") return "(a) is ADRC's own oscillation";
  if (criterion == "(b1)") {
    return "(b1) fails only when the baseline's quiet max|ev| is near ADRC's: ADRC's failure";
  }
  if (criterion == "(b2)") return "";
  if (criterion == "(c)") {
    return "(c) fails only when the baseline tracks better than ADRC: ADRC's failure";
  }
  if (criterion == "(d)") return "(d) is ADRC's own quiet max|ev| against the reference bench";
  return nullptr;
}

}  // namespace

bool baseline_may_fail(const std::string& criterion, std::string* why) {
  const char* reason = adrc_only(criterion);
  if (reason && *reason == 0) return true;
  *why =
      reason ? reason : "'" + criterion + "' is not a criterion (run, (a), (b1), (b2), (c), (d))";
  return false;
}

bool load_known_failures(const std::string& path, KnownFailures* out, std::string* error) {
  if (path.empty()) return true;
  std::vector<ListedLine> lines;
  if (!read_listed_lines("--known-failures", path, &lines, error)) return false;
  for (const ListedLine& l : lines) {
    const int n = l.number;
    const std::string& where = l.where;
    const std::string& reason = l.reason;
    const std::string& body = l.body;
    char bench[128], sit[64], crit[16], ctl[32];
    int joint = 0;
    double figure = 0, ceiling = 0;
    char extra = 0;
    if (std::sscanf(body.c_str(), "%127s %63s %d %15s %31s %lf<=%lf %c", bench, sit, &joint, crit,
                    ctl, &figure, &ceiling, &extra) != 7 ||
        joint < 0) {
      *error = where +
               "expected 'bench situation joint criterion baseline figure<=ceiling  # reason', "
               "e.g. 'j2_heavy_fric_high delighting 1 (b2) baseline-sgn 1.83<=2.2  # why'";
      return false;
    }
    control::ControllerKind kind;
    if (!control::parse_controller_kind(ctl, &kind)) {
      *error = where + "'" + ctl + "' is not a controller (baseline-sgn, baseline-sat)";
      return false;
    }
    const KnownKey key{bench, sit, joint, crit};
    if (out->count(key)) {
      *error = where + "listed twice (first on line " + std::to_string(out->at(key).line) + ")";
      return false;
    }
    if (reason.find_first_not_of(" \t") == std::string::npos) {
      *error = where + "a known failure needs its reason after #";
      return false;
    }
    // A baseline's run line: every baseline faulted in this (bench,
    // situation), the longest-running (figure, s) before the comparison's
    // minimum window (ceiling). ADRC's run line stays refused below.
    if (std::string(crit) == "run" && kind != control::ControllerKind::kAdrc) {
      if (joint != 0) {
        *error = where + "a run line is the run's, joint 0: 'bench situation 0 run baseline " +
                 "seconds<=window  # reason'";
        return false;
      }
      if (!(std::isfinite(figure) && std::isfinite(ceiling) && figure >= 0 && figure <= ceiling)) {
        *error = where +
                 "figure<=ceiling: on a run line the figure is the longest time a baseline ran "
                 "before its first fault (s, >= 0) and the ceiling the comparison's minimum "
                 "window, at least it";
        return false;
      }
      (*out)[key] = {ctl, figure, ceiling, reason, n};
      continue;
    }
    std::string why;
    if (!baseline_may_fail(crit, &why)) {
      *error = where + why + ": a known failure is only ever a baseline's, never ADRC's";
      return false;
    }
    if (joint == 0) {
      *error = where + "joint 0 is a run's line, not a criterion's: joints count from 1";
      return false;
    }
    if (kind == control::ControllerKind::kAdrc) {
      *error = where + "names adrc: a known failure is only ever a baseline's, never ADRC's";
      return false;
    }
    if (!(std::isfinite(figure) && std::isfinite(ceiling) && figure > 1.0 && figure <= ceiling)) {
      *error = where +
               "figure<=ceiling: the figure is the measured excess (> 1, a failure) and the "
               "ceiling is at least it";
      return false;
    }
    (*out)[key] = {ctl, figure, ceiling, reason, n};
  }
  return true;
}

}  // namespace mrm::lab
