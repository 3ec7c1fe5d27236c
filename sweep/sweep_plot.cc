// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep_plot.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "sim_bus/metrics_report.h"

extern char** environ;

namespace mrm::lab {

namespace {

using nlohmann::json;

// A name as a gnuplot string literal (double quotes; the names are file stems).
std::string q(std::string s) {
  std::replace(s.begin(), s.end(), '"', '\'');
  return "\"" + s + "\"";
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

using Case = std::pair<std::string, std::string>;  // (bench, situation)
// Spelled out: a braced {json, json} would convert through json's own pair support.
Case case_of(const json& r) {
  return {r.at("bench").get<std::string>(), r.at("situation").get<std::string>()};
}

struct Cell {
  double quiet = -1;  // ADRC quiet max|ev|; < 0: none
  double ratio = -1;  // baseline-sgn / ADRC
};

}  // namespace

bool write_sweep_plot(const json& s, const std::string& dir, std::string* error) {
  std::vector<std::string> benches, situations = s.at("situations");
  std::string ref;
  int max_joints = 1;
  for (const json& b : s.at("benches")) {
    benches.push_back(b.at("name"));
    if (b.at("reference").get<bool>()) ref = b.at("name");
    max_joints = std::max(max_joints, b.at("joints").get<int>());
  }
  // (bench, situation) -> per joint
  std::map<Case, std::vector<Cell>> cells;
  for (const json& r : s.at("runs")) {
    if (r.at("controller") != "adrc") continue;
    auto& v = cells[case_of(r)];
    for (const json& j : r.at("joints")) {
      v.resize(std::max<size_t>(v.size(), j.at("joint").get<size_t>()));
      v[j.at("joint").get<int>() - 1].quiet = j.at("max_abs_vel_err_quiet_rad_s");
    }
  }
  // A ratio against a faulted baseline-sgn run says nothing: left blank, marked void.
  std::set<Case> void_cases;
  for (const json& r : s.at("runs")) {
    if (r.at("controller") == "baseline-sgn" && r.value("faults", 0) > 0) {
      void_cases.insert(case_of(r));
    }
  }
  for (const json& r : s.at("ratios")) {
    if (void_cases.count(case_of(r))) continue;
    auto& v = cells[case_of(r)];
    const int j = r.at("joint");
    v.resize(std::max<size_t>(v.size(), j));
    if (r.at("quiet_vel_sgn_over_adrc").is_number()) {
      v[j - 1].ratio = r.at("quiet_vel_sgn_over_adrc");
    }
  }
  const std::string png = (std::filesystem::path(dir) / "sweep.png").string();
  std::ostringstream gp;
  const int bar_h = 360, rows = static_cast<int>(benches.size() * situations.size());
  const int heat_h = std::max(420, 18 * rows + 160);
  const int height = bar_h * static_cast<int>(situations.size()) + heat_h;
  gp << "# Written by mrm-lab sweep from summary.json; re-run: gnuplot sweep.gp\n"
     << "set terminal pngcairo size 1500," << height << " font \",10\" noenhanced\n"
     << "set output " << q(png) << "\n"
     << "set datafile missing '?'\nset multiplot\n";
  // One bar panel per situation.
  int panel = 0;
  for (const std::string& sit : situations) {
    double ref_quiet = 0;
    for (const Cell& c : cells[{ref, sit}]) ref_quiet = std::max(ref_quiet, c.quiet);
    gp << "$bars_" << panel << " << EOD\nbench";
    for (int j = 1; j <= max_joints; ++j) gp << " j" << j;
    gp << "\n";
    for (const std::string& b : benches) {
      gp << q(b);
      const std::vector<Cell>& v = cells[{b, sit}];
      for (int j = 0; j < max_joints; ++j) {
        gp << " " << (j < static_cast<int>(v.size()) && v[j].quiet > 0 ? num(v[j].quiet) : "?");
      }
      gp << "\n";
    }
    gp << "EOD\n"
       << "set size 1," << num(static_cast<double>(bar_h) / height) << "\n"
       << "set origin 0," << num(1.0 - static_cast<double>(bar_h) * (panel + 1) / height) << "\n"
       << "set title "
       << q(sit + ": ADRC quiet max|ev| per joint (rad/s, log); dashed: (d) 2x " + ref +
            "'s largest")
       << "\nset style data histograms\nset style histogram clustered gap 1\n"
       << "set style fill solid 0.85 border -1\nset logscale y\nset format y '%.0e'\n"
       << "set yrange [*:*]\nset xtics rotate by -20 nomirror\nset key outside right top\n"
       << "set grid ytics\n"
       << "plot for [j=2:" << max_joints + 1 << "] $bars_" << panel
       << " using j:xtic(1) title columnheader(j), " << num(2.0 * ref_quiet)
       << " with lines dt 2 lw 2 lc 'black' title '(d) bound'\n"
       << "unset logscale y\nunset grid\nunset format\n";
    ++panel;
  }
  // The heat map: rows bench/situation, columns joints.
  gp << "$heat << EOD\n";
  std::ostringstream ytics, labels;  // labels only where there is a figure (or a void one)
  int row = 0;
  for (const std::string& b : benches) {
    for (const std::string& sit : situations) {
      const std::vector<Cell>& v = cells[{b, sit}];
      for (int j = 0; j < max_joints; ++j) {
        const double r = j < static_cast<int>(v.size()) ? v[j].ratio : -1;
        gp << j + 1 << " " << row << " " << (r > 0 ? num(r) : "NaN") << "\n";
        char text[32];
        std::snprintf(text, sizeof text, "%.1f", r);
        if (r > 0 || (void_cases.count({b, sit}) && j < static_cast<int>(v.size()))) {
          labels << j + 1 << " " << row << " " << q(r > 0 ? text : "void") << "\n";
        }
      }
      ytics << (row ? ", " : "") << q(b + " / " + sit) << " " << row;
      ++row;
    }
  }
  // log10(3) sits at 0.4908 of the colour range [0.1, 100]: red below criterion (b).
  gp << "EOD\n$labels << EOD\n"
     << labels.str() << "EOD\n"
     << "set size 1," << num(static_cast<double>(heat_h) / height) << "\nset origin 0,0\n"
     << "set title 'baseline-sgn / ADRC quiet max|ev| (log colour; red: below 3, criterion "
        "(b); void: the baseline faulted)'\n"
     << "set style data points\nset xrange [0.5:" << max_joints + 0.5 << "]\nset yrange ["
     << rows - 0.5 << ":-0.5]\nset xtics 1 norotate\nset xlabel 'joint'\n"
     << "set ytics (" << ytics.str() << ") font ',8'\nset logscale cb\nset cbrange [0.1:100]\n"
     << "set palette defined (0 'dark-red', 0.49 'light-red', 0.4909 'light-green', 1 "
        "'dark-green')\n"
     << "set lmargin 34\nunset key\n"
     << "plot $heat using 1:2:3 with image, $labels using 1:2:3 with labels font ',8'\n"
     << "unset multiplot\n";
  const std::string script = (std::filesystem::path(dir) / "sweep.gp").string();
  if (!write_file_atomic(script, gp.str(), error)) return false;
  return run_gnuplot(script, error);
}

bool run_gnuplot(const std::string& script, std::string* error) {
  pid_t pid = 0;
  const char* argv[] = {"gnuplot", script.c_str(), nullptr};
  const int rc = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, const_cast<char**>(argv), environ);
  if (rc != 0) {
    *error = std::string("cannot run gnuplot (install Debian's gnuplot-nox): ") + std::strerror(rc);
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *error = "gnuplot failed on " + script;
    return false;
  }
  return true;
}

}  // namespace mrm::lab
