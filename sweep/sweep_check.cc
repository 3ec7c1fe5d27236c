// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep_check.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <vector>

#include "firmware/util/named_enum.h"

namespace mrm::lab {

namespace {

using nlohmann::json;

// VOID: compared against a baseline-sgn run that faulted (its figures are
// those of a stopped joint): neither PASS nor FAIL, and not acceptance.
#define MRM_VERDICTS(C) C(kPass, "PASS") C(kFail, "FAIL") C(kVoid, "VOID") C(kKnown, "KNOWN")
MRM_NAMED_ENUM(Verdict, MRM_VERDICTS)
const char* name(Verdict v) { return to_string(v); }

// bench situation joint criterion -> reason. Blank lines and lines starting
// with # are skipped; the reason follows a # on the line.
using KnownKey = std::tuple<std::string, std::string, int, std::string>;
bool load_known(const std::string& path, std::map<KnownKey, std::string>* out, std::string* error) {
  if (path.empty()) return true;
  std::ifstream in(path);
  if (!in) {
    *error = "--known-failures " + path + ": cannot read";
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const size_t hash = line.find('#');
    const std::string reason = hash == std::string::npos ? "" : line.substr(hash + 1);
    const std::string body = line.substr(0, hash);
    if (body.find_first_not_of(" \t") == std::string::npos) continue;
    char bench[128], sit[64], crit[16];
    int joint = 0;
    char extra = 0;
    if (std::sscanf(body.c_str(), "%127s %63s %d %15s %c", bench, sit, &joint, crit, &extra) != 4 ||
        joint < 0) {
      *error = path + ":" + std::to_string(n) +
               ": expected 'bench situation joint criterion  # reason', e.g. "
               "'j2_spring delighting 1 (a)  # why'";
      return false;
    }
    if (reason.find_first_not_of(" \t") == std::string::npos) {
      *error = path + ":" + std::to_string(n) + ": a known failure needs its reason after #";
      return false;
    }
    (*out)[{bench, sit, joint, crit}] = reason;
  }
  return true;
}

struct Line {
  Verdict verdict;
  std::string bench, situation;
  int joint;
  std::string criterion, figure;
  double value, bound;
  bool at_most;  // value <= bound passes (else value >= bound)
  std::string note;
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
    std::snprintf(buf, sizeof buf, "%-4s %-24s %-11s %2d %-3s %-28s %10.3e %2s %10.3e %6.2fx%s%s\n",
                  name(l.verdict), l.bench.c_str(), l.situation.c_str(), l.joint,
                  l.criterion.c_str(), l.figure.c_str(), l.value, l.at_most ? "<=" : ">=", l.bound,
                  excess(l), l.note.empty() ? "" : "  ", l.note.c_str());
    out += buf;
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
    std::map<std::pair<std::string, std::string>, std::map<std::string, const json*>> runs;
    std::vector<std::pair<std::string, std::string>> order;  // the summary's order
    for (const json& r : s.at("runs")) {
      const std::pair<std::string, std::string> key{r.at("bench").get<std::string>(),
                                                    r.at("situation").get<std::string>()};
      if (!runs.count(key)) order.push_back(key);
      runs[key][r.at("controller")] = &r;
    }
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
                         r->at("error").get<std::string>()});
        ran = false;
      }
      if (!ran) continue;
      const json& ja = a->second->at("joints");
      const json& jb = b->second->at("joints");
      const uint64_t faults_a = a->second->at("faults"), faults_b = b->second->at("faults");
      if (faults_a) {
        lines.push_back({Verdict::kFail, key.first, key.second, 0, "run", "adrc joint faults",
                         static_cast<double>(faults_a), 0, true, "the ADRC run faulted"});
      }
      const std::string warn = a->second->at("warnings").empty() ? "" : "adrc run has warnings";
      const std::string voidednote = faults_b ? "baseline-sgn faulted: not comparable" : "";
      for (size_t i = 0; i < ja.size() && i < jb.size(); ++i) {
        const json &x = ja[i], &y = jb[i];
        const int joint = x.at("joint");
        auto add = [&](const char* crit, const char* figure, double value, double bound,
                       bool at_most, std::string note, bool against_baseline) {
          Verdict v = (at_most ? value <= bound : value >= bound) ? Verdict::kPass : Verdict::kFail;
          if (against_baseline && faults_b) {
            v = Verdict::kVoid;
            note = voidednote;
          }
          lines.push_back(
              {v, key.first, key.second, joint, crit, figure, value, bound, at_most, note});
        };
        const double quiet_a = x.at("max_abs_vel_err_quiet_rad_s"),
                     quiet_b = y.at("max_abs_vel_err_quiet_rad_s");
        const double tv_a = x.at("torque_tv_nm_s"), tv_b = y.at("torque_tv_nm_s");
        char quiet_osc[96];
        std::snprintf(quiet_osc, sizeof quiet_osc, "whole run %.3e (window from %.2f s)",
                      x.at("osc_rms_rad_s").get<double>(), x.at("osc_window_s").get<double>());
        add("(a)", "adrc osc_rms clear of events", x.at("osc_quiet_rms_rad_s"), o.osc_bound_rad_s,
            true, std::string(quiet_osc) + (warn.empty() ? "" : "; " + warn), false);
        add("(b1)", "sgn/adrc quiet max|ev|", quiet_a > 0 ? quiet_b / quiet_a : 0.0, o.ratio_min,
            false, "", true);
        add("(b2)", "sgn/adrc torque TV", tv_a > 0 ? tv_b / tv_a : 0.0, o.ratio_min, false, "",
            true);
        add("(c)", "adrc max|e| rad (<= sgn)", x.at("max_abs_pos_err_rad"),
            y.at("max_abs_pos_err_rad"), true, "", true);
        char ref_note[128];
        std::snprintf(ref_note, sizeof ref_note, "%gx %s's %.3e", o.reference_factor, ref.c_str(),
                      ref_quiet);
        add("(d)", "adrc quiet max|ev| rad/s", quiet_a, o.reference_factor * ref_quiet, true,
            ref_note, false);
      }
    }
    std::map<KnownKey, std::string> known;
    if (!load_known(o.known_failures, &known, error)) return false;
    std::map<KnownKey, bool> listed_seen;
    for (Line& l : lines) {
      const auto it = known.find({l.bench, l.situation, l.joint, l.criterion});
      if (it == known.end()) continue;
      listed_seen[it->first] = true;
      if (l.verdict == Verdict::kFail) {
        l.verdict = Verdict::kKnown;
        l.note += (l.note.empty() ? "known:" : "; known:") + it->second;
      } else if (l.verdict == Verdict::kPass) {
        l.verdict = Verdict::kFail;
        l.note += "; listed as a known failure but passes: remove it from " + o.known_failures;
        ++out->stale;
      }
    }
    for (const auto& [k, reason] : known) {
      if (listed_seen.count(k)) continue;
      lines.push_back({Verdict::kFail, std::get<0>(k), std::get<1>(k), std::get<2>(k),
                       std::get<3>(k), "known failure not in the sweep", 0, 0, true,
                       "listed in " + o.known_failures + " but not run: remove it or run it"});
      ++out->stale;
    }
    out->pass = out->fail = out->voided = out->known = 0;
    std::map<std::string, int> fails_by;  // criterion -> count
    for (const Line& l : lines) {
      if (l.verdict == Verdict::kPass) ++out->pass;
      if (l.verdict == Verdict::kVoid) ++out->voided;
      if (l.verdict == Verdict::kKnown) ++out->known;
      if (l.verdict == Verdict::kFail) {
        ++out->fail;
        fails_by[l.criterion]++;
      }
    }
    char buf[256];
    out->report = render(lines);
    std::snprintf(buf, sizeof buf,
                  "check: %d PASS, %d FAIL, %d VOID, %d KNOWN (reference %s, osc bound %.3g "
                  "rad/s)\n",
                  out->pass, out->fail, out->voided, out->known, ref.c_str(), o.osc_bound_rad_s);
    out->report += buf;
    for (const auto& [crit, n] : fails_by) {
      std::snprintf(buf, sizeof buf, "  %s: %d FAIL\n", crit.c_str(), n);
      out->report += buf;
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
