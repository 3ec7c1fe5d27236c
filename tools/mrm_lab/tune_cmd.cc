// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/tune_cmd.h"

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include "bench_config/bench_loader.h"
#include "identify/report.h"
#include "identify/tuning.h"

namespace mrm::lab {

namespace {

using Conditions = std::vector<std::pair<std::string, std::vector<control::JointControlParams>>>;

// The identified estimates into every condition's joints, and what the
// robust terms are sized from. "" or what is wrong, naming the key.
std::string apply_identified(const std::string& path, bool estimates, Conditions* c,
                             std::vector<identify::JointIdentification>* ids) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return path + ": " + e.what();
  }
  const YAML::Node joints = root["joints"];
  if (!joints || !joints.IsSequence() || joints.size() != c->front().second.size())
    return path + ": joints: expected " + std::to_string(c->front().second.size()) +
           " joints (the bench's)";
  size_t count = 0;
  const auto* table = control::joint_control_param_table(&count);
  for (size_t i = 0; i < joints.size(); ++i) {
    const std::string at = path + ": joints[" + std::to_string(i) + "]";
    const YAML::Node ctl = joints[i]["controller"], idn = joints[i]["identified"];
    if (!ctl || !ctl.IsMap()) return at + ".controller: missing";
    if (!idn || !idn.IsMap()) return at + ".identified: missing (write it with mrm-trace identify)";
    for (const auto& kv : ctl) {
      const std::string key = kv.first.as<std::string>();
      const control::ParamInfo<control::JointControlParams>* row = nullptr;
      for (size_t r = 0; r < count; ++r) {
        if (key == table[r].name) row = &table[r];
      }
      if (!row) return at + ".controller." + key + ": not a controller parameter";
      if (estimates) {
        for (auto& [name, js] : *c) row->set(js[i], kv.second.as<double>());
      }
    }
    identify::JointIdentification j;
    try {
      j.friction.ripple_amplitude = {idn["ripple_amplitude_nm"].as<double>(),
                                     idn["ripple_amplitude_ci95_nm"].as<double>()};
      j.friction.fc = {ctl["fc_hat_nm"].as<double>(), idn["fc_ci95_nm"].as<double>()};
      j.friction.fs = {ctl["fs_hat_nm"].as<double>(), idn["fs_ci95_nm"].as<double>()};
      j.noise.encoder_step_rad = idn["encoder_step_rad"].as<double>();
      j.noise.noise.encoder_rms_rad = idn["encoder_noise_rms_rad"].as<double>();
      j.noise.noise.torque_rms_nm = idn["torque_noise_rms_nm"].as<double>();
    } catch (const YAML::Exception& e) {
      return at + ": " + e.what();
    }
    ids->push_back(j);
  }
  return "";
}

void print_margins(const std::vector<identify::JointMargin>& margins, bool noise) {
  std::printf("%-10s %5s %16s %14s %9s", "condition", "joint", "spectral radius", "least damping",
              "at (Hz)");
  if (noise) std::printf(" %15s %15s %16s", "noise TV Nm/s", "noise tau rms", "law v rms rad/s");
  std::printf("\n");
  for (const identify::JointMargin& m : margins) {
    std::printf("%-10s %5d %16.5f %14.4f %9.1f", m.condition.c_str(), m.joint,
                m.worst.spectral_radius, m.worst.min_damping, m.worst.min_damping_hz);
    if (noise)
      std::printf(" %15.3f %15.3g %16.3g", m.noise.torque_tv_nm_s, m.noise.torque_rms_nm,
                  m.noise.law_velocity_rms_rad_s);
    std::printf("\n");
  }
  std::printf(
      "stated margins: spectral radius <= %.4f, damping >= %.2f, over carried inertia "
      "0..60 Im gamma^2 and friction estimates off by 30 %%\n",
      analysis::kMaxSpectralRadius, analysis::kMinDamping);
  if (noise)
    std::printf(
        "noise (the identified sensors through the linear loop, worst over the carried "
        "inertias): the law's velocity ripple 2 sigma <= friction_v_eps_rad_s\n");
}

// The bench with its conditions file replaced by `conditions` (a copy of the
// bench file next to nothing: both file references made absolute).
std::string bench_with_conditions(const std::string& bench, const std::string& conditions,
                                  std::string* error) {
  namespace fs = std::filesystem;
  YAML::Node b;
  try {
    b = YAML::LoadFile(bench);
  } catch (const YAML::Exception& e) {
    *error = bench + ": " + e.what();
    return "";
  }
  const fs::path dir = fs::absolute(bench).parent_path();
  if (!b["bench"] || !b["bench"]["situations_file"]) {
    *error = bench + ": bench.situations_file: missing";
    return "";
  }
  b["bench"]["situations_file"] = (dir / b["bench"]["situations_file"].as<std::string>()).string();
  b["bench"]["conditions_file"] = fs::absolute(conditions).string();
  const std::string tmp =
      (fs::temp_directory_path() / ("mrm-lab-tune-" + std::to_string(::getpid()) + ".yaml"))
          .string();
  if (!identify::write_file(tmp, YAML::Dump(b) + "\n", error)) return "";
  return tmp;
}

}  // namespace

CLI::App* add_tune_command(CLI::App* app, TuneOptions* o) {
  CLI::App* c = app->add_subcommand("tune",
                                    "Gains from identified modules (the largest ESO bandwidth "
                                    "that keeps the margins); or --check a conditions file.");
  c->add_option("--config", o->config, "bench file (YAML)")->required()->check(CLI::ExistingFile);
  c->add_option("--identified", o->identified, "controller.yaml written by mrm-trace identify")
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "conditions file to write (with --identified)");
  c->add_option("--check", o->check,
                "a conditions file (YAML) whose margins to print as it is, on the bench's "
                "joints (exit 1 if one is lost; with --identified, the noise figures too); "
                "without it, the robust terms are sized from the identification and omega0 is "
                "the bandwidth of least noise among those that keep every margin")
      ->check(CLI::ExistingFile);
  return c;
}

int run_tune(const TuneOptions& o) {
  if (o.check.empty() && o.identified.empty()) {
    std::fprintf(stderr, "mrm-lab tune: give --identified FILE, or --check CONDITIONS\n");
    return 2;
  }
  if (o.check.empty() && o.out.empty()) {
    std::fprintf(stderr, "mrm-lab tune: --identified needs --out FILE (the conditions file)\n");
    return 2;
  }
  if (!o.check.empty() && !o.out.empty()) {
    std::fprintf(stderr, "mrm-lab tune: --check writes nothing (drop --out)\n");
    return 2;
  }
  sim::BenchConfig bench;
  std::string error;
  config::LoadOptions lo;
  lo.family_margins = false;  // this command states them
  lo.estimates_optional = o.check.empty();
  std::string path = o.config;
  if (!o.check.empty()) path = bench_with_conditions(o.config, o.check, &error);
  const bool loaded = !path.empty() && config::load_bench(path, &bench, &error, lo);
  if (path != o.config && !path.empty()) std::remove(path.c_str());
  if (!loaded) {
    std::fprintf(stderr, "mrm-lab tune: %s\n", error.c_str());
    return 2;
  }
  Conditions conditions(bench.control.begin(), bench.control.end());
  std::vector<identify::JointIdentification> ids;
  if (!o.identified.empty()) {
    const std::string bad = apply_identified(o.identified, o.check.empty(), &conditions, &ids);
    if (!bad.empty()) {
      std::fprintf(stderr, "mrm-lab tune: %s\n", bad.c_str());
      return 2;
    }
  }
  if (!o.check.empty()) {
    std::vector<identify::JointMargin> margins;
    const std::string why = identify::margins_of(conditions, ids, &margins);
    std::printf("%s on %s:\n", o.check.c_str(), o.config.c_str());
    print_margins(margins, !ids.empty());
    if (!why.empty()) {
      std::printf("NOT KEPT: %s\n", why.c_str());
      return 1;
    }
    std::printf("kept by every joint in every condition\n");
    return 0;
  }
  const identify::Tuning t = identify::tune(conditions, ids);
  if (!t.ok) {
    std::fprintf(stderr, "mrm-lab tune: %s\n", t.error.c_str());
    return 1;
  }
  print_margins(t.margins, true);
  std::printf(
      "eso_omega0_rad_s %.1f: the least noise torque variation of the bandwidths that keep every "
      "margin (the next step, %.1f: %s)\n",
      t.omega0, t.next_omega0, t.next_fails.empty() ? "none tried" : t.next_fails.c_str());
  std::printf("rho_f_nm %.4g, rho_n_nm %.4g\n", t.rho_f, t.rho_n);
  // The bench's conditions file with the tuned keys in `common`.
  YAML::Node bench_yaml = YAML::LoadFile(o.config);
  const std::filesystem::path base = std::filesystem::path(o.config).parent_path() /
                                     bench_yaml["bench"]["conditions_file"].as<std::string>();
  YAML::Node cond = YAML::LoadFile(base.string());
  cond["common"]["eso_omega0_rad_s"] = t.omega0;
  cond["common"]["rho_f_nm"] = t.rho_f;
  cond["common"]["rho_n_nm"] = t.rho_n;
  std::ostringstream text;
  text << "# SPDX-License-Identifier: Apache-2.0\n# " << base.string()
       << " tuned by mrm-lab tune from " << o.identified << "\n"
       << YAML::Dump(cond) << "\n";
  if (!identify::write_file(o.out, text.str(), &error)) {
    std::fprintf(stderr, "mrm-lab tune: %s\n", error.c_str());
    return 2;
  }
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace mrm::lab
