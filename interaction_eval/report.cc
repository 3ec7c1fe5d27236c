// SPDX-License-Identifier: Apache-2.0
#include "interaction_eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "sim_bus/metrics_report.h"
#include "sweep/sweep_plot.h"

namespace mrm::eval {

void Tally::add(const CaseResult& r) {
  monitor.merge(r.monitor);
  baseline.merge(r.baseline);
  ++cases;
  simulated_s += r.simulated_s;
  joint_s += r.simulated_s * r.joints;
}

void EvalSummary::add(const CaseResult& r) {
  all.add(r);
  by_mode[r.c.mode == sim::DisturbanceMode::kA ? "A" : "B"].add(r);
  by_member[r.c.member].add(r);
  by_situation[r.c.situation].add(r);
  CaseResult light = r;
  light.beating.clear();
  light.monitor.latencies_s.clear();
  light.baseline.latencies_s.clear();
  cases.push_back(std::move(light));
}

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string ms(double s) { return std::isnan(s) ? "-" : fmt("%.1f", 1e3 * s); }

std::string pct(uint64_t a, uint64_t b) {
  return b ? fmt("%.2f %%", 100.0 * static_cast<double>(a) / static_cast<double>(b)) : "-";
}

void row(std::ostringstream& os, const std::string& label, const char* det, const Score& s,
         bool classifies) {
  os << "| " << label << " | " << det << " | " << s.events << " | " << s.detected << " | "
     << pct(s.detected, s.events) << " | " << s.false_alarms << " | "
     << fmt("%.2f", s.quiet_s / 3600.0) << " | " << fmt("%.2f", s.false_alarms_per_hour()) << " | "
     << ms(s.latency_quantile(0.5)) << " | " << ms(s.latency_quantile(0.95)) << " | "
     << (classifies ? fmt("%.2f %%", 100.0 * s.classification_accuracy()) : std::string("-"))
     << " | " << s.fragments << " | " << s.retriggers << " |\n";
}

void header(std::ostringstream& os, const char* first) {
  os << "| " << first
     << " | detector | events | detected | rate | false alarms | quiet joint-hours | per hour | "
        "latency median ms | p95 ms | class accuracy | fragments | re-triggers |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

void tally_rows(std::ostringstream& os, const std::string& label, const Tally& t) {
  row(os, label, "monitor", t.monitor, true);
  row(os, label, "baseline", t.baseline, false);
}

const char* const kTruthNames[] = {"tap", "handshake", "beating", "other (push, half-sine)"};

void confusion(std::ostringstream& os, const Score& s, bool classifies) {
  if (classifies) {
    os << "| truth \\ monitor | tap | handshake | beating | none | missed |\n"
       << "|---|---|---|---|---|---|\n";
  } else {
    os << "| truth \\ baseline | detected | missed |\n|---|---|---|\n";
  }
  for (int c = 0; c < kTruthCount; ++c) {
    os << "| " << kTruthNames[c] << " | ";
    if (classifies) {
      for (Predicted p :
           {Predicted::kTap, Predicted::kHandshake, Predicted::kBeating, Predicted::kNone})
        os << s.confusion[c][static_cast<int>(p)] << " | ";
    } else {
      os << s.detected_by_class[c] << " | ";
    }
    os << s.missed_by_class[c] << " |\n";
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::llround(p * static_cast<double>(v.size() - 1)))];
}

void yield_section(std::ostringstream& os, const EvalSummary& s) {
  const size_t n = std::min(s.beating_off.size(), s.beating_on.size());
  os << "\n## Yielding on beating\n\n";
  if (n == 0) {
    os << "No beating episode with yielding on.\n";
    return;
  }
  std::vector<double> so, son, mo, mon, sr, mr, rec_off, rec_on;
  size_t never_off = 0, never_on = 0;
  for (size_t k = 0; k < n; ++k) {
    const BeatingYield &a = s.beating_off[k], &b = s.beating_on[k];
    so.push_back(a.peak_sensed_nm);
    son.push_back(b.peak_sensed_nm);
    mo.push_back(a.peak_motor_nm);
    mon.push_back(b.peak_motor_nm);
    if (a.peak_sensed_nm > 0) sr.push_back(b.peak_sensed_nm / a.peak_sensed_nm);
    if (a.peak_motor_nm > 0) mr.push_back(b.peak_motor_nm / a.peak_motor_nm);
    if (a.recovery_s >= 0)
      rec_off.push_back(a.recovery_s);
    else
      ++never_off;
    if (b.recovery_s >= 0)
      rec_on.push_back(b.recovery_s);
    else
      ++never_on;
  }
  os << n
     << " beating episodes x joints, each run with yielding off and on (same events, seed, "
        "member, mode). Peak rise over the value at the onset:\n\n"
     << "| | yield off, median | yield on, median | on / off per episode: median | p95 | max |\n"
     << "|---|---|---|---|---|---|\n"
     << "| sensed joint torque [Nm] | " << fmt("%.4f", median(so)) << " | "
     << fmt("%.4f", median(son)) << " | " << fmt("%.3f", median(sr)) << " | "
     << fmt("%.3f", quantile(sr, 0.95)) << " | " << fmt("%.3f", quantile(sr, 1.0)) << " |\n"
     << "| motor torque [Nm, motor side] | " << fmt("%.4f", median(mo)) << " | "
     << fmt("%.4f", median(mon)) << " | " << fmt("%.3f", median(mr)) << " | "
     << fmt("%.3f", quantile(mr, 0.95)) << " | " << fmt("%.3f", quantile(mr, 1.0)) << " |\n\n"
     << "Tracking after the release: from the episode's end until |e| stays within the joint's "
        "quiet-motion max |e| of the yield-off run for 1 s:\n\n"
     << "| | median s | p95 s | max s | not within before the next episode "
        "|\n|---|---|---|---|---|\n"
     << "| yield off | " << fmt("%.3f", median(rec_off)) << " | "
     << fmt("%.3f", quantile(rec_off, 0.95)) << " | " << fmt("%.3f", quantile(rec_off, 1.0))
     << " | " << never_off << " of " << n << " |\n"
     << "| yield on | " << fmt("%.3f", median(rec_on)) << " | "
     << fmt("%.3f", quantile(rec_on, 0.95)) << " | " << fmt("%.3f", quantile(rec_on, 1.0)) << " | "
     << never_on << " of " << n << " |\n";
}

}  // namespace

std::string summary_markdown(const EvalSummary& s) {
  std::ostringstream os;
  const Tally& a = s.all;
  os << "# Interaction evaluation\n\n`" << s.command << "`\n\n"
     << a.cases << " runs, " << fmt("%.2f", a.simulated_s / 3600.0) << " h simulated ("
     << fmt("%.2f", a.joint_s / 3600.0)
     << " joint-hours); quiet motion: " << fmt("%.2f", a.monitor.quiet_s / 3600.0)
     << " joint-hours. The baseline is the momentum observer with a threshold: it detects, it "
        "does not classify.\n\n## All runs, and by disturbance mode\n\n";
  header(os, "runs");
  tally_rows(os, "all", a);
  for (const auto& [m, t] : s.by_mode) tally_rows(os, "mode " + m, t);
  os << "\n## By situation (trajectories and condition; the contacts are random)\n\n";
  header(os, "situation");
  for (const auto& [m, t] : s.by_situation) tally_rows(os, m, t);
  os << "\n## By family member\n\n";
  header(os, "member");
  for (const auto& [m, t] : s.by_member) tally_rows(os, m, t);
  os << "\n## Confusion: the monitor (every joint of every run)\n\n";
  confusion(os, a.monitor, true);
  os << "\n## Confusion: the baseline\n\n";
  confusion(os, a.baseline, false);
  if (s.with_yield) yield_section(os, s);
  std::string lines;
  targets_met(s, &lines);
  os << "\n## The targets (monitor)\n\n" << lines;
  return os.str();
}

bool targets_met(const EvalSummary& s, std::string* lines) {
  const Score& m = s.all.monitor;
  std::ostringstream os;
  bool ok = true;
  auto line = [&](const char* what, bool met, const std::string& value, const std::string& miss) {
    os << "- " << what << ": " << value << (met ? " (met)" : " (MISSED by " + miss + ")") << "\n";
    ok = ok && met;
  };
  const double rate = m.detection_rate(), fa = m.false_alarms_per_hour();
  const double lat = m.latency_quantile(0.5), acc = m.classification_accuracy();
  line("detected >= 99 %", rate >= 0.99, fmt("%.2f %%", 100 * rate),
       fmt("%.2f points", 100 * (0.99 - rate)));
  line("false alarms < 1 per hour of quiet motion", fa < 1.0, fmt("%.2f / h", fa),
       fmt("%.2f / h", fa - 1.0));
  line("median onset latency <= 20 ms", !std::isnan(lat) && lat <= 0.020, ms(lat) + " ms",
       ms(lat - 0.020) + " ms");
  line("classification accuracy >= 90 %", acc >= 0.90, fmt("%.2f %%", 100 * acc),
       fmt("%.2f points", 100 * (0.90 - acc)));
  *lines = os.str();
  return ok;
}

namespace {

std::string csv(const EvalSummary& s) {
  std::ostringstream os;
  os << "member,situation,mode,seed,detector,events,detected,false_alarms,quiet_s,retriggers,"
        "fragments,correct_class,classified\n";
  for (const CaseResult& r : s.cases) {
    for (int d = 0; d < 2; ++d) {
      const Score& sc = d == 0 ? r.monitor : r.baseline;
      uint64_t right = 0, all = 0;
      const Predicted same[3] = {Predicted::kTap, Predicted::kHandshake, Predicted::kBeating};
      for (int c = 0; c < 3; ++c) {
        for (int p = 0; p < kPredictedCount; ++p) all += sc.confusion[c][p];
        right += sc.confusion[c][static_cast<int>(same[c])];
      }
      os << r.c.member << "," << r.c.situation << ","
         << (r.c.mode == sim::DisturbanceMode::kA ? "A" : "B") << "," << r.c.seed << ","
         << (d == 0 ? "monitor" : "baseline") << "," << sc.events << "," << sc.detected << ","
         << sc.false_alarms << "," << fmt("%.3f", sc.quiet_s) << "," << sc.retriggers << ","
         << sc.fragments << "," << (d == 0 ? right : 0) << "," << (d == 0 ? all : 0) << "\n";
    }
  }
  return os.str();
}

// The picture: the monitor's confusion matrix (row-normalised, counts
// written), and both detectors' onset latencies as distribution functions.
std::string gnuplot_script(const EvalSummary& s, const std::string& dir) {
  const Score& m = s.all.monitor;
  std::ostringstream gp;
  gp << "# Written by mrm-lab interaction; re-run: gnuplot interaction.gp\n"
     << "set terminal pngcairo size 1400,560 font \",10\" noenhanced\n"
     << "set output \"" << (std::filesystem::path(dir) / "interaction.png").string() << "\"\n"
     << "$cm << EOD\n";
  const Predicted cols[4] = {Predicted::kTap, Predicted::kHandshake, Predicted::kBeating,
                             Predicted::kNone};
  for (int c = 0; c < kTruthCount; ++c) {
    const double total = static_cast<double>(m.events_by_class[c]);
    for (int p = 0; p < 5; ++p) {
      const uint64_t v = p < 4 ? m.confusion[c][static_cast<int>(cols[p])] : m.missed_by_class[c];
      gp << p << " " << (kTruthCount - 1 - c) << " "
         << (total > 0 ? static_cast<double>(v) / total : 0.0) << " " << v << "\n";
    }
  }
  gp << "EOD\n";
  for (int d = 0; d < 2; ++d) {
    std::vector<double> v = d == 0 ? m.latencies_s : s.all.baseline.latencies_s;
    std::sort(v.begin(), v.end());
    gp << (d == 0 ? "$lm" : "$lb") << " << EOD\n";
    const size_t step = std::max<size_t>(1, v.size() / 400);
    for (size_t k = 0; k < v.size(); k += step)
      gp << 1e3 * v[k] << " " << static_cast<double>(k + 1) / static_cast<double>(v.size()) << "\n";
    if (!v.empty()) gp << 1e3 * v.back() << " 1\n";
    gp << "EOD\n";
  }
  gp << "set multiplot layout 1,2\n"
     << "set title \"monitor: truth class (rows) against the class given (share of the row)\"\n"
     << "set xtics (\"tap\" 0, \"handshake\" 1, \"beating\" 2, \"none\" 3, \"missed\" 4)\n"
     << "set ytics (\"tap\" 3, \"handshake\" 2, \"beating\" 1, \"other\" 0)\n"
     << "set xrange [-0.5:4.5]\nset yrange [-0.5:3.5]\nset cbrange [0:1]\nunset key\n"
     << "set palette defined (0 'white', 1 '#1f77b4')\n"
     << "plot $cm using 1:2:3 with image, $cm using 1:2:(sprintf('%d', $4)) with labels\n"
     << "unset xtics\nunset ytics\nset xtics\nset ytics\nset autoscale\nunset colorbox\n"
     << "set title \"onset latency (detected episodes, every joint)\"\n"
     << "set xlabel \"latency [ms]\"\nset ylabel \"share of the detected episodes\"\n"
     << "set logscale x\nset grid\nset key bottom right\nset yrange [0:1]\n"
     << "set arrow from 20, graph 0 to 20, graph 1 nohead dt 2\n"
     << "plot $lm using ($1 > 0.5 ? $1 : 0.5):2 with steps lw 2 title \"monitor\", "
        "$lb using ($1 > 0.5 ? $1 : 0.5):2 with steps lw 2 title \"momentum observer\"\n"
     << "unset multiplot\n";
  return gp.str();
}

}  // namespace

bool write_report(const EvalSummary& s, const std::string& dir, bool picture, std::string* error) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  if (!lab::write_file_atomic((d / "interaction.md").string(), summary_markdown(s), error) ||
      !lab::write_file_atomic((d / "interaction.csv").string(), csv(s), error))
    return false;
  const std::string gp = (d / "interaction.gp").string();
  if (!lab::write_file_atomic(gp, gnuplot_script(s, dir), error)) return false;
  return !picture || lab::run_gnuplot(gp, error);
}

}  // namespace mrm::eval
