// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/torque_need_cmd.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>
#include <vector>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "sim_bus/chain_dynamics.h"
#include "sim_bus/torque_need.h"

namespace mrm::lab {

namespace {

constexpr const char* kAbout =
    "The motor torque each joint needs for the situations' trajectories (inverse dynamics "
    "with the rotors and the true friction, plus the contact's bound) against tau_max: "
    "whether a trajectory is the motor's limit. Computed, not simulated.";

}  // namespace

CLI::App* add_torque_need_command(CLI::App* app, TorqueNeedOptions* o) {
  o->config = config::default_bench_config();
  CLI::App* c = app->add_subcommand("torque-need", kAbout);
  c->add_option("--config", o->config, "bench file (YAML)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  c->add_option("--scale", o->scale,
                "J=S,...: joint J (1-based) follows its trajectory at trajectory_scale S "
                "instead of the file's, e.g. 1=1,2=1,3=0.6,4=0.6");
  c->add_flag("--largest", o->largest,
              "also the largest factor (<= 1) on the --scale joints' amplitudes that each "
              "motor carries in every situation");
  c->add_option("--dt", o->dt_s, "sampling step of the trajectory [s]")
      ->capture_default_str()
      ->check(CLI::Range(1e-5, 0.1));
  return c;
}

namespace {

// "J=S,..." -> factors on the file's trajectory_scale and the joints named.
bool parse_scale(const std::string& text, const sim::BenchConfig& b, std::vector<double>* factor,
                 std::vector<int>* named, std::string* error) {
  factor->assign(b.n(), 1.0);
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int j = 0;
    double s = 0;
    char extra = 0;
    if (std::sscanf(item.c_str(), "%d=%lf %c", &j, &s, &extra) != 2 || j < 1 || j > b.n()) {
      *error = "--scale '" + item + "': expected J=S with J a joint 1.." + std::to_string(b.n());
      return false;
    }
    const double file = b.joints[j - 1].trajectory_scale;
    if (file == 0.0) {
      *error = "--scale " + item + ": joint " + std::to_string(j) + " has trajectory_scale 0";
      return false;
    }
    (*factor)[j - 1] = s / file;
    named->push_back(j - 1);
  }
  return true;
}

// The bench with the --scale amplitudes; false with *error on bad input.
bool scaled_bench(const TorqueNeedOptions& o, sim::BenchConfig* b, std::vector<int>* named,
                  std::string* error) {
  std::vector<double> factor;
  if (!config::load_bench(o.config, b, error) || !parse_scale(o.scale, *b, &factor, named, error)) {
    return false;
  }
  if (o.largest && named->empty()) {
    *error = "--largest scales the --scale joints: give --scale";
    return false;
  }
  for (int i = 0; i < b->n(); ++i) b->joints[i].trajectory_scale *= factor[i];
  return true;
}

}  // namespace

int run_torque_need(const TorqueNeedOptions& o) {
  sim::BenchConfig b;
  std::vector<int> named;
  std::string error;
  if (!scaled_bench(o, &b, &named, &error)) {
    std::fprintf(stderr, "mrm-lab torque-need: %s\n", error.c_str());
    return 2;
  }
  std::printf(
      "%s (%s sensor): motor torque for the trajectories, rigid inverse dynamics with rotors "
      "and true friction, every %.3g s. peak: the largest |tau| (at s); dyn, frict: its parts "
      "then; max dyn: the dynamics part's own largest; worst: peak + contact\n",
      o.config.c_str(), to_string(b.plant.sensor_model), o.dt_s);
  std::printf("%-11s %2s %6s %10s %8s %10s %10s %10s %10s %10s %10s %7s\n", "situation", "j",
              "scale", "peak Nm", "at s", "dyn Nm", "frict Nm", "max dyn Nm", "contact Nm",
              "worst Nm", "tau_max", "ratio");
  bool all_fit = true;
  std::vector<double> worst_ratio(b.n(), 0.0);
  for (const auto& [name, sit] : b.situations) {
    const std::vector<sim::JointTorqueNeed> need = sim::torque_need(b, sit, o.dt_s);
    for (int i = 0; i < b.n(); ++i) {
      const sim::JointTorqueNeed& n = need[i];
      const double ratio = n.worst_nm() / n.tau_max_nm;
      worst_ratio[i] = std::max(worst_ratio[i], ratio);
      all_fit = all_fit && ratio <= 1.0;
      std::printf(
          "%-11s %2d %6.3g %10.4f %8.3f %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f %6.2fx%s\n",
          name.c_str(), i + 1, b.joints[i].trajectory_scale, n.peak_nm, n.peak_t_s, n.dynamics_nm,
          n.friction_nm, n.dynamics_peak_nm, n.contact_nm, n.worst_nm(), n.tau_max_nm, ratio,
          ratio > 1.0 ? "  SATURATES" : "");
    }
  }
  // What each motor carries besides its own rotor, at q = 0 (the chain stretched).
  const double zero[sim::kMaxJoints] = {};
  sim::ArmTerms at_zero;
  sim::arm_terms(b.plant, zero, zero, nullptr, sim::ArmRotors::kRigid, &at_zero);
  std::printf("carried inertia at q = 0, in units of the joint's own Im gamma^2:");
  for (int i = 0; i < b.n(); ++i) {
    const sim::JointPlantParams& j = b.plant.joints[i];
    const double own = j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio;
    std::printf(" %d: %.1f%s", i + 1, (at_zero.mass[i][i] - own) / own, i + 1 < b.n() ? "," : "\n");
  }
  for (int i = 0; i < b.n(); ++i) {
    if (worst_ratio[i] > 1.0) {
      std::printf("joint %d: needs %.2fx its tau_max (worst situation)\n", i + 1, worst_ratio[i]);
    }
  }
  if (o.largest) {
    std::printf("largest factor on the amplitudes of joints");
    for (int j : named) std::printf(" %d", j + 1);
    std::printf(" (scale as given = 1) each motor carries in every situation:\n");
    double overall = 1.0;
    for (int i = 0; i < b.n(); ++i) {
      const double c = sim::largest_amplitude_factor(b, i, named, o.dt_s, 1.0, 1e-3);
      overall = std::min(overall, c);
      if (c < 1.0) std::printf("  joint %d: %.3f\n", i + 1, c);
    }
    std::printf("  every motor: %.3f%s\n", overall, overall >= 1.0 ? " (all carry it)" : "");
  }
  return all_fit ? 0 : 1;
}

}  // namespace mrm::lab
