// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep_check.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "firmware/util/named_enum.h"
#include "sweep/known_failures.h"

namespace mrm::lab {

namespace {

using nlohmann::json;

// VOID: baseline-sgn faulted and no other baseline ran without a fault, so
// there is nothing to compare with: it fails. (A comparison made against
// another baseline because baseline-sgn faulted gets its own PASS/FAIL/KNOWN.)
#define MRM_VERDICTS(C) C(kPass, "PASS") C(kFail, "FAIL") C(kVoid, "VOID") C(kKnown, "KNOWN")
MRM_NAMED_ENUM(Verdict, MRM_VERDICTS)
const char* name(Verdict v) { return to_string(v); }

using Runs = std::map<std::string, const json*>;  // controller -> run

bool healthy(const json& run) {
  return run.at("ok").get<bool>() && !run.at("joints").empty() &&
         run.at("faults").get<uint64_t>() == 0;
}

// The comparison's baseline: baseline-sgn unless it faulted, else the other
// non-ADRC run without a fault that tracks best (smallest max|e| over its
// joints); null when there is none.
const json* comparison_baseline(const Runs& ctl) {
  const json* sgn = ctl.at("baseline-sgn");
  if (healthy(*sgn)) return sgn;
  const json* best = nullptr;
  double best_e = 0;
  for (const auto& [controller, run] : ctl) {
    if (controller == "adrc" || controller == "baseline-sgn" || !healthy(*run)) continue;
    double e = 0;
    for (const json& j : run->at("joints"))
      e = std::max(e, j.at("max_abs_pos_err_rad").get<double>());
    if (!best || e < best_e) {
      best = run;
      best_e = e;
    }
  }
  return best;
}

struct Line {
  Verdict verdict;
  std::string bench, situation;
  int joint;
  std::string criterion, figure;
  double value, bound;
  bool at_most;  // value <= bound passes (else value >= bound)
  std::string note;
  std::string baseline;    // the comparison's (empty: ADRC's own criterion or none)
  bool voided;             // a comparison where baseline-sgn faulted
  bool run_known = false;  // a VOID without a comparison that a baseline's run line lists
};

std::string same_file_key(const std::string& p) {
  std::error_code ec;
  const auto c = std::filesystem::weakly_canonical(p, ec);
  return ec ? p : c.string();
}

// How many times the figure is beyond its bound (> 1: FAIL), so a report says by how much.
double excess(const Line& l) {
  if (l.at_most) return l.bound > 0 ? l.value / l.bound : 0.0;
  return l.value > 0 ? l.bound / l.value : 1e9;
}

std::string render(const std::vector<Line>& lines) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-4s %-24s %-11s %2s %-3s %-28s %10s %2s %10s %7s\n", "", "bench",
                "situation", "j", "", "figure", "value", "", "bound", "excess");
  out += buf;
  for (const Line& l : lines) {
    std::snprintf(buf, sizeof buf, "%-4s %-24s %-11s %2d %-3s %-28s %10.3e %2s %10.3e %6.2fx",
                  name(l.verdict), l.bench.c_str(), l.situation.c_str(), l.joint,
                  l.criterion.c_str(), l.figure.c_str(), l.value, l.at_most ? "<=" : ">=", l.bound,
                  excess(l));
    // The note after the columns, whole (it can be longer than the buffer).
    out += buf + (l.note.empty() ? "" : "  " + l.note) + "\n";
  }
  return out;
}

}  // namespace

bool check_summary(const json& s, const CheckOptions& o, CheckOutcome* out, std::string* error) {
  try {
    // The reference bench: named by --reference, else marked in the summary.
    std::string ref;
    for (const json& b : s.at("benches")) {
      const bool match = o.reference.empty()
                             ? b.at("reference").get<bool>()
                             : same_file_key(b.at("path")) == same_file_key(o.reference);
      if (match) ref = b.at("name");
    }
    if (ref.empty()) {
      *error = o.reference.empty() ? "no bench is marked as the reference"
                                   : "--reference " + o.reference + ": not a bench of the sweep";
      return false;
    }
    // (bench, situation) -> controller -> run
    std::map<std::pair<std::string, std::string>, Runs> runs;
    std::vector<std::pair<std::string, std::string>> order;  // the summary's order
    for (const json& r : s.at("runs")) {
      const std::pair<std::string, std::string> key{r.at("bench").get<std::string>(),
                                                    r.at("situation").get<std::string>()};
      if (!runs.count(key)) order.push_back(key);
      runs[key][r.at("controller")] = &r;
    }
    // The reruns before a baseline's fault (before_fault.h), the same way.
    std::map<std::pair<std::string, std::string>, Runs> windows;
    static const json kNone = json::array();
    for (const json& r : s.contains("before_fault") ? s.at("before_fault") : kNone) {
      windows[{r.at("bench").get<std::string>(), r.at("situation").get<std::string>()}]
             [r.at("controller")] = &r;
    }
    // Where every baseline faulted and none was compared: how long the
    // longest-running ones ran before their first fault (a run line's figure).
    struct Uncompared {
      double longest_s = 0;
      std::set<std::string> longest;  // the baselines that ran that long
    };
    std::map<std::pair<std::string, std::string>, Uncompared> uncompared;
    std::vector<Line> lines;
    for (const auto& key : order) {
      const auto& ctl = runs[key];
      const auto a = ctl.find("adrc"), b = ctl.find("baseline-sgn");
      if (a == ctl.end() || b == ctl.end()) {
        *error = key.first + "/" + key.second +
                 ": the criteria compare adrc with baseline-sgn; run both (--controller all)";
        return false;
      }
      const auto rr = runs.find({ref, key.second});
      if (rr == runs.end() || !rr->second.count("adrc")) {
        *error = "(d): the reference bench " + ref + " has no adrc run of situation " + key.second;
        return false;
      }
      double ref_quiet = 0.0;
      for (const json& j : rr->second.at("adrc")->at("joints")) {
        ref_quiet = std::max(ref_quiet, j.at("max_abs_vel_err_quiet_rad_s").get<double>());
      }
      // A run that did not finish has no figures: it fails, it is not skipped.
      bool ran = true;
      for (const json* r : {a->second, b->second}) {
        if (r->at("ok").get<bool>() && !r->at("joints").empty()) continue;
        lines.push_back({Verdict::kFail, key.first, key.second, 0, "run",
                         r->at("controller").get<std::string>() + " did not run", 0, 0, true,
                         r->at("error").get<std::string>(), "", false});
        ran = false;
      }
      if (!ran) continue;
      const json& ja = a->second->at("joints");
      const uint64_t faults_a = a->second->at("faults");
      if (faults_a) {
        lines.push_back({Verdict::kFail, key.first, key.second, 0, "run", "adrc joint faults",
                         static_cast<double>(faults_a), 0, true, "the ADRC run faulted", "",
                         false});
      }
      const std::string warn = a->second->at("warnings").empty() ? "" : "adrc run has warnings";
      // The comparison's baseline: baseline-sgn, or where it faulted (VOID) the
      // best other baseline that did not; none: VOID without a comparison.
      const bool voided = b->second->at("faults").get<uint64_t>() != 0;
      const json* cmp = comparison_baseline(ctl);
      const json* adrc_cmp = a->second;  // the ADRC run the comparison takes its figures from
      std::string over = "";
      if (!cmp) {  // every baseline faulted: before the fault, where the sweep reran it
        const auto w = windows.find(key);
        for (const auto& [controller, run] : w == windows.end() ? Runs{} : w->second) {
          if (controller == "adrc" || !healthy(*run) || !w->second.count("adrc")) continue;
          cmp = run;
          adrc_cmp = w->second.at("adrc");
          char buf[160];
          std::snprintf(buf, sizeof buf, " before its fault, both over 0-%.3f s",
                        run->at("window_s").get<double>());
          over = buf;
        }
      }
      if (voided && !cmp) {
        Uncompared& u = uncompared[key];
        for (const auto& [controller, run] : ctl) {
          if (controller == "adrc" || run->at("first_fault_s").is_null()) continue;
          const double t = run->at("first_fault_s");
          if (t > u.longest_s || u.longest.empty()) u.longest.clear(), u.longest_s = t;
          if (t == u.longest_s) u.longest.insert(controller);
        }
      }
      const std::string cmp_name = cmp ? cmp->at("controller").get<std::string>() : "";
      const std::string cmp_short =
          cmp_name.rfind("baseline-", 0) == 0 ? cmp_name.substr(9) : cmp_name;
      const std::string void_note =
          !voided ? ""
          : cmp   ? "VOID against baseline-sgn (faulted): compared with " + cmp_name + over
                  : "VOID: baseline-sgn faulted and no other baseline ran without a fault "
                    "or long enough before it: nothing compared (run --controller all)";
      const json* jc = cmp ? &cmp->at("joints") : nullptr;
      const json& jac = adrc_cmp->at("joints");
      for (size_t i = 0; i < ja.size(); ++i) {
        const json& x = ja[i];
        const json& xc = i < jac.size() ? jac[i] : x;  // ADRC's figures in the comparison
        const json* y = jc && i < jc->size() ? &(*jc)[i] : nullptr;
        const int joint = x.at("joint");
        auto add = [&](const char* crit, const std::string& figure, double value, double bound,
                       bool at_most, std::string note, bool against_baseline) {
          Verdict v = (at_most ? value <= bound : value >= bound) ? Verdict::kPass : Verdict::kFail;
          if (against_baseline && !y) v = Verdict::kVoid;
          if (against_baseline && voided) note += (note.empty() ? "" : "; ") + void_note;
          lines.push_back({v, key.first, key.second, joint, crit, figure, value, bound, at_most,
                           note, against_baseline ? cmp_name : "", against_baseline && voided});
        };
        const double quiet_a = x.at("max_abs_vel_err_quiet_rad_s");
        const double quiet_ac = xc.at("max_abs_vel_err_quiet_rad_s");
        const double tv_a = xc.at("torque_tv_nm_s");
        const double quiet_b = y ? y->at("max_abs_vel_err_quiet_rad_s").get<double>() : 0.0;
        const double tv_b = y ? y->at("torque_tv_nm_s").get<double>() : 0.0;
        const double max_e_b = y ? y->at("max_abs_pos_err_rad").get<double>() : 0.0;
        char quiet_osc[96];
        std::snprintf(quiet_osc, sizeof quiet_osc, "whole run %.3e (window from %.2f s)",
                      x.at("osc_rms_rad_s").get<double>(), x.at("osc_window_s").get<double>());
        add("(a)", "adrc osc_rms clear of events", x.at("osc_quiet_rms_rad_s"), o.osc_bound_rad_s,
            true, std::string(quiet_osc) + (warn.empty() ? "" : "; " + warn), false);
        const std::string vs = y ? cmp_short : "none";
        add("(b1)", vs + "/adrc quiet max|ev|", quiet_ac > 0 ? quiet_b / quiet_ac : 0.0,
            o.ratio_min, false, "", true);
        add("(b2)", vs + "/adrc torque TV", tv_a > 0 ? tv_b / tv_a : 0.0, o.ratio_min, false, "",
            true);
        add("(c)", "adrc max|e| rad (<= " + vs + ")", xc.at("max_abs_pos_err_rad"), max_e_b, true,
            "", true);
        char ref_note[128];
        std::snprintf(ref_note, sizeof ref_note, "%gx %s's %.3e", o.reference_factor, ref.c_str(),
                      ref_quiet);
        add("(d)", "adrc quiet max|ev| rad/s", quiet_a, o.reference_factor * ref_quiet, true,
            ref_note, false);
      }
    }
    KnownFailures known;
    if (!load_known_failures(o.known_failures, &known, error)) return false;
    // Where ADRC fails its own criteria (a fault: the whole run; (a), (d): the
    // joint) a comparison's failure is not a baseline's: no KNOWN line excuses it.
    std::set<std::tuple<std::string, std::string, int>> adrc_failed;
    for (const Line& l : lines) {
      if (l.verdict == Verdict::kFail && l.baseline.empty()) {
        adrc_failed.insert({l.bench, l.situation, l.joint});
      }
    }
    // The members the sweep left out on purpose (--exclude-file, --only-file):
    // their known lines are neither honoured nor stale.
    std::map<std::string, std::string> left_out;  // bench -> why
    for (const json& m : s.contains("left_out") ? s.at("left_out") : kNone) {
      left_out[m.at("bench").get<std::string>()] = m.at("reason").get<std::string>();
    }
    std::map<KnownKey, bool> listed_seen;
    for (const auto& [k, listed] : known) {
      if (left_out.count(std::get<0>(k))) listed_seen[k] = true;
    }
    char buf[512];
    for (Line& l : lines) {
      if (l.criterion == "run") continue;  // ADRC's run: never known (a run line is below)
      const auto it = known.find({l.bench, l.situation, l.joint, l.criterion});
      if (it == known.end()) continue;
      listed_seen[it->first] = true;
      const KnownFailure& k = it->second;
      const std::string where = o.known_failures + ":" + std::to_string(k.line);
      if (l.verdict == Verdict::kPass) {
        l.verdict = Verdict::kFail;
        l.note += "; listed as a known failure but passes: remove " + where;
        ++out->stale;
      } else if (l.verdict == Verdict::kFail &&
                 (adrc_failed.count({l.bench, l.situation, 0}) ||
                  adrc_failed.count({l.bench, l.situation, l.joint}))) {
        l.note += "; " + where +
                  " lists it, but ADRC fails its own criteria here: not a "
                  "baseline's failure";
      } else if (l.verdict == Verdict::kFail && k.baseline != l.baseline) {
        l.note += "; " + where + " lists it against " + k.baseline + ", compared with " +
                  l.baseline + ": not that known failure";
      } else if (l.verdict == Verdict::kFail && excess(l) > k.ceiling) {
        std::snprintf(buf, sizeof buf,
                      "; known failure beyond its ceiling: excess %.3g > %.3g (%s, listed at %.3g)",
                      excess(l), k.ceiling, where.c_str(), k.figure);
        l.note += buf;
      } else if (l.verdict == Verdict::kFail) {
        l.verdict = Verdict::kKnown;
        std::snprintf(buf, sizeof buf, "known (%.3g<=%.3g, listed at %.3g):", excess(l), k.ceiling,
                      k.figure);
        l.note += (l.note.empty() ? "" : "; ") + std::string(buf) + k.reason;
      }
    }
    // Baselines' run lines: every baseline faulted, before the comparison's
    // window; the (bench, situation)'s VOIDs without a comparison are KNOWN.
    for (const auto& [k, listed] : known) {
      if (std::get<3>(k) != "run" || listed_seen.count(k)) continue;
      const std::pair<std::string, std::string> key{std::get<0>(k), std::get<1>(k)};
      if (!runs.count(key)) continue;  // not in the sweep: below
      listed_seen[k] = true;
      const std::string where = o.known_failures + ":" + std::to_string(listed.line);
      const auto u = uncompared.find(key);
      std::string problem;
      if (u == uncompared.end()) {
        problem = "a baseline did not fault or ran long enough to be compared: remove " + where;
      } else if (u->second.longest_s > listed.ceiling) {
        std::snprintf(buf, sizeof buf,
                      "a baseline ran %.3f s before its fault, beyond the ceiling %.3g s (%s)",
                      u->second.longest_s, listed.ceiling, where.c_str());
        problem = buf;
      } else if (!u->second.longest.count(listed.baseline)) {
        problem = where + " names " + listed.baseline + ", but " + *u->second.longest.begin() +
                  " ran longest";
      }
      const double longest = u == uncompared.end() ? 0.0 : u->second.longest_s;
      if (!problem.empty()) {
        lines.push_back({Verdict::kFail, key.first, key.second, 0, "run",
                         "baseline run known failure", longest, listed.ceiling, true, problem,
                         listed.baseline, false});
        ++out->stale;
        continue;
      }
      std::snprintf(buf, sizeof buf,
                    "known (every baseline faulted, %s after %.3f s<=%.3g, listed at %.3g):",
                    listed.baseline.c_str(), longest, listed.ceiling, listed.figure);
      for (Line& l : lines) {
        if (l.bench != key.first || l.situation != key.second || l.verdict != Verdict::kVoid)
          continue;
        l.verdict = Verdict::kKnown;
        l.run_known = true;
        l.note += "; " + std::string(buf) + listed.reason;
      }
    }
    for (const auto& [k, listed] : known) {
      if (listed_seen.count(k)) continue;
      lines.push_back({Verdict::kFail, std::get<0>(k), std::get<1>(k), std::get<2>(k),
                       std::get<3>(k), "known failure not in the sweep", 0, 0, true,
                       o.known_failures + ":" + std::to_string(listed.line) +
                           " lists it but it was not run: remove it or run it",
                       listed.baseline, false});
      ++out->stale;
    }
    out->pass = out->fail = out->voided = out->void_compared = out->void_known = out->known = 0;
    std::map<std::string, int> fails_by;  // criterion -> count
    for (const Line& l : lines) {
      if (l.voided) ++out->voided;
      if (l.run_known) ++out->void_known;
      if (l.voided && l.verdict != Verdict::kVoid && !l.run_known) ++out->void_compared;
      if (l.verdict == Verdict::kPass) ++out->pass;
      if (l.verdict == Verdict::kKnown) ++out->known;
      if (l.verdict == Verdict::kFail || l.verdict == Verdict::kVoid) {
        ++out->fail;
        fails_by[l.criterion + (l.verdict == Verdict::kVoid ? " VOID" : "")]++;
      }
    }
    out->report.clear();
    for (const auto& [bench, why] : left_out) {
      out->report += "LEFT OUT of this check: " + bench + ": " + why + "\n";
    }
    out->report += render(lines);
    std::snprintf(buf, sizeof buf,
                  "check: %d PASS, %d FAIL, %d KNOWN, %d VOID (baseline-sgn faulted: %d compared "
                  "with another baseline, %d without a comparison: %d KNOWN by a baseline's run "
                  "line, %d FAIL) (reference %s, osc bound %.3g rad/s)\n",
                  out->pass, out->fail, out->known, out->voided, out->void_compared,
                  out->voided - out->void_compared, out->void_known,
                  out->voided - out->void_compared - out->void_known, ref.c_str(),
                  o.osc_bound_rad_s);
    out->report += buf;
    for (const auto& [crit, n] : fails_by) {
      std::snprintf(buf, sizeof buf, "  %s: %d FAIL\n", crit.c_str(), n);
      out->report += buf;
    }
    if (!left_out.empty()) {
      std::snprintf(buf, sizeof buf,
                    "check: %zu member(s) LEFT OUT, not checked here:", left_out.size());
      out->report += buf;
      for (const auto& [bench, why] : left_out) out->report += " " + bench;
      out->report += "\n";
    }
    return true;
  } catch (const json::exception& e) {
    *error = std::string("malformed summary: ") + e.what();
    return false;
  }
}

int check_summary_file(const std::string& path, const CheckOptions& options) {
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "mrm-lab check: %s: cannot open\n", path.c_str());
    return 2;
  }
  json s;
  try {
    f >> s;
  } catch (const json::exception& e) {
    std::fprintf(stderr, "mrm-lab check: %s: not JSON: %s\n", path.c_str(), e.what());
    return 2;
  }
  CheckOutcome out;
  std::string error;
  if (!check_summary(s, options, &out, &error)) {
    std::fprintf(stderr, "mrm-lab check: %s: %s\n", path.c_str(), error.c_str());
    return 2;
  }
  std::fputs(out.report.c_str(), stdout);
  return out.accepted() ? 0 : 1;
}

}  // namespace mrm::lab
