// SPDX-License-Identifier: Apache-2.0
// mrm-loop-analysis: the linearised closed loop of each joint of a bench
// (closed_loop_model.h) as the link inertia the joint carries grows, for the
// law the firmware runs and for the whole-torque-feedback law it replaced.
//   mrm-loop-analysis --config config/bench_2joint.yaml            worst cases
//   mrm-loop-analysis --table --out docs/loop-analysis.dat          per inertia
//   mrm-loop-analysis --check                                       margins, exit 1 if not kept
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "loop_analysis/closed_loop_model.h"
#include "loop_analysis/elastic_loop_model.h"
#include "loop_analysis/friction_drift.h"

namespace {

using mrm::analysis::FamilyRange;
using mrm::analysis::LawVariant;
using mrm::analysis::LoopPoint;

constexpr double kPi = 3.14159265358979323846;

// The law before the redesign: whole torque feedback, stale-sample ESO, and
// its bandwidth then (200 rad/s).
mrm::control::JointControlParams before(mrm::control::JointControlParams p, double omega0) {
  p.eso_omega0_rad_s = omega0;
  return p;
}

// Over friction slopes and velocities at one inertia ratio: the largest
// spectral radius and the least damping.
void at_ratio(const mrm::control::JointControlParams& p, const FamilyRange& range, double ratio,
              LawVariant law, double* rho, double* zeta) {
  *rho = 0.0;
  *zeta = 1.0;
  for (LoopPoint at : mrm::analysis::family_grid(p, range)) {
    if (at.carried_inertia_ratio != 0.0) continue;  // take the slopes/velocities of one ratio
    at.carried_inertia_ratio = ratio;
    const auto s = mrm::analysis::spectrum(p, at, law);
    *rho = std::max(*rho, s.spectral_radius);
    *zeta = std::min(*zeta, s.min_damping);
  }
}

// Opens PATH.tmp for an optional output file and writes its header; false
// (with a message naming the flag) when it cannot.
bool open_output(const char* flag, const std::string& path, const char* header,
                 std::ofstream* out) {
  if (path.empty()) return true;
  out->open(path + ".tmp");
  if (!*out) {
    std::fprintf(stderr, "mrm-loop-analysis: %s %s: cannot write\n", flag, path.c_str());
    return false;
  }
  *out << header << '\n';
  return true;
}

// Closes an output opened by open_output and moves it into place.
bool finish_output(const char* flag, const std::string& path, std::ofstream* out) {
  if (path.empty()) return true;
  out->close();
  if (!*out || std::rename((path + ".tmp").c_str(), path.c_str()) != 0) {
    std::fprintf(stderr, "mrm-loop-analysis: %s %s: cannot write\n", flag, path.c_str());
    std::remove((path + ".tmp").c_str());
    return false;
  }
  return true;
}

// An elastic module (its declared torque sensor): the elastic loop's worst
// case over the same range, the true sensor +-20 % off its declaration
// (docs/loop-analysis.md, the elastic joint). Reported, not checked: the
// margins are the rigid model's.
void print_elastic(const mrm::control::JointControlParams& p, const FamilyRange& range) {
  mrm::analysis::ElasticRange r;
  r.family = range;
  const auto wc = mrm::analysis::elastic_worst_case(p, r);
  std::printf(
      "          elastic (Ks %.3g Nm/rad, zeta %.3g, %s encoder): rho %.4f (M/Jm %.2f, Ks %.3g) "
      "zeta %+.3f @%5.1f Hz (M/Jm %.2f, c %+.3f)\n",
      p.torque_sensor_stiffness_nm_per_rad, p.torque_sensor_damping_ratio,
      to_string(p.position_sensors), wc.spectral_radius, wc.at_radius.loop.carried_inertia_ratio,
      wc.at_radius.stiffness_nm_per_rad, wc.min_damping, wc.min_damping_hz,
      wc.at_damping.loop.carried_inertia_ratio, wc.at_damping.loop.friction_slope_nms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mrm-loop-analysis: eigenvalues of one joint's linearised closed loop (ADRC law, "
      "split torque feedback, sensor-synchronous ESO, rigid torque sensor, one sample of "
      "sensor delay) as the carried link inertia grows from 0 to --max-ratio x Im gamma^2, "
      "over the friction slopes and velocities of the module's own model. "
      "See docs/loop-analysis.md."};
  std::string config = mrm::config::default_bench_config(), condition = "all", out, eigen_out;
  int joint = 0;
  double max_ratio = 60.0, friction_error = 0.3, before_omega0 = 200.0;
  bool table = false, check = false, drift = false;
  std::vector<std::string> overrides;
  app.add_option("--config", config, "bench file (YAML)")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  app.add_option("--condition", condition, "a condition of the conditions file, or all")
      ->capture_default_str();
  mrm::cli::add_number(&app, "--joint", &joint, {0, 63, "", false, "0: every joint"},
                       "1-based joint (0: every joint)")
      ->capture_default_str();
  mrm::cli::add_number(&app, "--max-ratio", &max_ratio, {0, 1000, "", true},
                       "largest carried inertia M / (Im gamma^2)")
      ->capture_default_str();
  mrm::cli::add_number(&app, "--friction-error", &friction_error, {0, 0.9, ""},
                       "relative error of the friction estimates the grid spans")
      ->capture_default_str();
  mrm::cli::add_number(&app, "--before-omega0", &before_omega0, {0, 1e5, "rad/s", true},
                       "ESO bandwidth of the replaced law, for the comparison")
      ->capture_default_str();
  app.add_flag("--table", table, "print spectral radius and least damping per inertia ratio");
  app.add_option("--out", out, "with --table: also write the table to this file (gnuplot data)")
      ->check(mrm::cli::output_file());
  app.add_option("--eigen-out", eigen_out,
                 "with --table: write every eigenvalue modulus per inertia ratio at the "
                 "Stribeck dip (the least damped friction point) to this file, both laws")
      ->check(mrm::cli::output_file());
  app.add_flag("--drift", drift,
               "over the friction drift range instead: true friction 0.5x-1.6x the estimates, "
               "the law's friction-scale estimate converged or 0.1 behind (docs/loop-analysis.md, "
               "\"Friction that drifts\"), with the friction-scale observer and without it");
  app.add_flag("--check", check,
               "exit 1 unless the firmware law keeps the margins (spectral radius <= 0.9999, "
               "damping >= 0.05) over the whole range");
  app.add_option("--set", overrides,
                 "KEY=VALUE: override a controller parameter of every joint and condition "
                 "(what-if; see mrm-lab params)");
  MRM_CLI_PARSE(app, argc, argv);

  mrm::sim::BenchConfig bench;
  std::string error;
  // Gains that lose the margins must load: showing where they fail is the point.
  mrm::config::LoadOptions load;
  load.family_margins = false;
  if (!mrm::config::load_bench(config, &bench, &error, load)) {
    std::fprintf(stderr, "mrm-loop-analysis: %s\n", error.c_str());
    return 2;
  }
  for (const std::string& kv : overrides) {
    const size_t eq = kv.find('=');
    size_t n = 0;
    const auto* table_rows = mrm::control::joint_control_param_table(&n);
    const auto* row = std::find_if(table_rows, table_rows + n, [&](const auto& r) {
      return eq != std::string::npos && kv.compare(0, eq, r.name) == 0 && std::strlen(r.name) == eq;
    });
    char* end = nullptr;
    const double value = (eq == std::string::npos) ? 0.0 : std::strtod(kv.c_str() + eq + 1, &end);
    if (row == table_rows + n || end == nullptr || *end != '\0' || !(value >= row->min) ||
        !(value <= row->max)) {
      std::fprintf(stderr,
                   "mrm-loop-analysis: --set %s: expected KEY=VALUE with a controller parameter "
                   "in its range (mrm-lab params)\n",
                   kv.c_str());
      return 2;
    }
    for (auto& [name, joints] : bench.control) {
      for (auto& p : joints) row->set(p, value);
    }
  }
  if (condition != "all" && !bench.control.count(condition)) {
    std::fprintf(stderr, "mrm-loop-analysis: --condition %s: not a condition of %s\n",
                 condition.c_str(), config.c_str());
    return 2;
  }
  if (joint < 0 || joint > bench.plant.n) {
    std::fprintf(stderr, "mrm-loop-analysis: --joint %d: %s has joints 1..%d\n", joint,
                 config.c_str(), bench.plant.n);
    return 2;
  }
  const FamilyRange range{max_ratio, friction_error};
  // Each output goes to PATH.tmp and is renamed at the end: never half-written.
  std::ofstream data, eigen;
  if (!open_output("--out", out,
                   "# condition joint ratio rho_firmware zeta_firmware rho_before zeta_before",
                   &data) ||
      !open_output("--eigen-out", eigen_out,
                   "# condition joint ratio law(1 firmware, 0 before) modulus frequency_hz",
                   &eigen)) {
    return 2;
  }
  bool ok = true;
  std::printf("%-9s %5s  %-38s  %-38s\n", "condition", "joint",
              "firmware law: max rho (at M/Jm, c)", "whole torque feedback: max rho");
  for (const auto& [name, joints] : bench.control) {
    if (condition != "all" && name != condition) continue;
    for (size_t i = 0; i < joints.size(); ++i) {
      if (joint != 0 && static_cast<int>(i + 1) != joint) continue;
      const auto& p = joints[i];
      if (drift) {
        const mrm::analysis::DriftRange dr{0.5, 1.6, 0.1, max_ratio};
        const auto with = mrm::analysis::drift_worst_case(p, dr);
        auto off = p;
        off.friction_scale_gain_per_s = 0.0;
        const auto without = mrm::analysis::drift_worst_case(off, dr);
        const bool keeps = with.spectral_radius <= mrm::analysis::kMaxSpectralRadius &&
                           with.min_damping >= mrm::analysis::kMinDamping;
        ok = ok && keeps;
        std::printf(
            "%-9s %5zu  drift: rho %.4f zeta %.3f @%4.1f Hz (M/Jm %.2f, c %+.3f, w %.3f, "
            "lambda %.2f)  observer off: rho %.4f zeta %+.3f @%4.1f Hz (c %+.3f)  %s\n",
            name.c_str(), i + 1, with.spectral_radius, with.min_damping, with.min_damping_hz,
            with.at_damping.carried_inertia_ratio, with.at_damping.friction_slope_nms,
            with.at_damping.velocity_rad_s, with.at_damping.friction_scale, without.spectral_radius,
            without.min_damping, without.min_damping_hz, without.at_damping.friction_slope_nms,
            keeps ? "keeps the margins" : "VIOLATES the margins");
        continue;
      }
      const auto fw = mrm::analysis::worst_case(p, range, LawVariant::kFirmware);
      const auto old = mrm::analysis::worst_case(before(p, before_omega0), range,
                                                 LawVariant::kWholeTorqueFeedback);
      const bool keeps = fw.spectral_radius <= mrm::analysis::kMaxSpectralRadius &&
                         fw.min_damping >= mrm::analysis::kMinDamping;
      ok = ok && keeps;
      std::printf(
          "%-9s %5zu  rho %.4f (%.1f, %+.3f) zeta %.3f @%4.1f Hz  rho %.4f (%.1f) zeta %+.3f "
          "@%4.1f "
          "Hz  %s\n",
          name.c_str(), i + 1, fw.spectral_radius, fw.at_radius.carried_inertia_ratio,
          fw.at_radius.friction_slope_nms, fw.min_damping, fw.min_damping_hz, old.spectral_radius,
          old.at_radius.carried_inertia_ratio, old.min_damping, old.min_damping_hz,
          keeps ? "keeps the margins" : "VIOLATES the margins");
      std::printf("          least damped at M/Jm %.2f, c %+.3f Nm s/rad, w %.3f rad/s\n",
                  fw.at_damping.carried_inertia_ratio, fw.at_damping.friction_slope_nms,
                  fw.at_damping.velocity_rad_s);
      if (mrm::control::is_elastic(p)) print_elastic(p, range);
      if (!table) continue;
      std::printf("  %8s  %10s %10s  %10s %10s\n", "M/Jm", "rho", "zeta", "rho_before",
                  "zeta_before");
      for (double ratio = 0.0; ratio <= max_ratio * 1.0000001;
           ratio = (ratio < 0.05) ? 0.05 : ratio * 1.25) {
        double r1, z1, r0, z0;
        at_ratio(p, range, ratio, LawVariant::kFirmware, &r1, &z1);
        at_ratio(before(p, before_omega0), range, ratio, LawVariant::kWholeTorqueFeedback, &r0,
                 &z0);
        std::printf("  %8.2f  %10.5f %10.3f  %10.5f %10.3f\n", ratio, r1, z1, r0, z0);
        if (eigen) {
          // The Stribeck dip: the most negative friction slope of the grid.
          LoopPoint dip;
          dip.friction_slope_nms = 1e9;
          for (const LoopPoint& at : mrm::analysis::family_grid(p, range)) {
            if (at.carried_inertia_ratio == 0.0 && at.friction_slope_nms < dip.friction_slope_nms) {
              dip = at;
            }
          }
          dip.carried_inertia_ratio = ratio;
          for (int law = 0; law < 2; ++law) {
            const auto s = law ? mrm::analysis::spectrum(p, dip, LawVariant::kFirmware)
                               : mrm::analysis::spectrum(before(p, before_omega0), dip,
                                                         LawVariant::kWholeTorqueFeedback);
            for (const auto& z : s.eigenvalues) {
              eigen << name << ' ' << i + 1 << ' ' << ratio << ' ' << law << ' ' << std::abs(z)
                    << ' ' << std::abs(std::arg(z)) / (2.0 * kPi * p.period_s) << '\n';
            }
          }
        }
        if (data) {
          data << name << ' ' << i + 1 << ' ' << ratio << ' ' << r1 << ' ' << z1 << ' ' << r0 << ' '
               << z0 << '\n';
        }
      }
    }
  }
  if (!finish_output("--out", out, &data) || !finish_output("--eigen-out", eigen_out, &eigen)) {
    return 2;
  }
  if (check && !ok) {
    std::fprintf(stderr, "mrm-loop-analysis: the margins are not kept (see above)\n");
    return 1;
  }
  return 0;
}
