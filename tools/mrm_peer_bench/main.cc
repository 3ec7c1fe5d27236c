// SPDX-License-Identifier: Apache-2.0
// mrm-peer-bench: the project's plant beside MuJoCo (Debian libmujoco-dev) on
// the same arms, planar as each bench file says and spatial (every second
// joint turned perpendicular), under the same open-loop motor torques
// (peer_run.h). For each arm:
//   - the plant's own integration error: the file's integrator and substeps
//     against RK4 at 100 steps a period;
//   - MuJoCo's integrator and timestep: the fastest of Euler, implicit and
//     RK4 at 1..64 steps a period whose trajectory is within --tolerance of
//     MuJoCo's own RK4 at 100 steps a period; by default the tolerance is the
//     plant's own error, so both run at the accuracy the bench has chosen;
//   - the agreement: the largest |q| difference of the two at those settings,
//     and of the two fine solutions (the model gap: MuJoCo has the rotors'
//     armature only, not eq. (1)'s coupling, mujoco_peer/mjcf.h);
//   - the cost: CPU seconds per simulated second of each, medians of
//     --repeats alternating runs in this process, and their ratio.
// Prints one table (docs/speed.md has it). Exit 2 on a bad flag or bench file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "mujoco_peer/peer_run.h"

namespace {

using mrm::mujoco_peer::max_deviation;
using mrm::mujoco_peer::MjcfOptions;
using mrm::mujoco_peer::Trajectory;

constexpr int kFineSteps = 100;  // steps a period of both fine references

struct Choice {
  const char* integrator = "";
  int steps = 0;
  double error = 0.0;  // against MuJoCo's fine solution
};

struct Settings {
  double agree_s = 2.0, cost_s = 10.0, tolerance = 0.0, amplitude = 0.1;
  int repeats = 5;
};

// The cheapest MuJoCo setting within the tolerance of its fine solution:
// for each integrator the fewest steps a period (1..64, doubling) within it,
// then the fastest of those by CPU time (1 simulated s, median of 3).
bool choose(const mrm::sim::PlantParams& p, double period, int periods, const Settings& s,
            double tolerance, const Trajectory& fine, Choice* out, std::string* error) {
  const char* integrators[] = {"Euler", "implicit", "RK4"};
  double best_s = 0.0;
  for (const char* integ : integrators) {
    for (int steps = 1; steps <= 64; steps *= 2) {
      MjcfOptions o;
      o.armature = true;
      o.integrator = integ;
      o.timestep_s = period / steps;
      const Trajectory t =
          mrm::mujoco_peer::mujoco_trajectory(p, o, period, periods, s.amplitude, error);
      if (t.q.empty()) return false;
      const double e = max_deviation(t, fine);
      if (e > tolerance) continue;
      const int timed = static_cast<int>(1.0 / period + 0.5);
      const double cpu = mrm::mujoco_peer::cpu_cost(p, o, period, timed, s.amplitude, 3).mujoco_s;
      if (best_s == 0.0 || cpu < best_s) {
        best_s = cpu;
        *out = Choice{integ, steps, e};
      }
      break;  // more steps cost more
    }
  }
  if (best_s == 0.0) *error = "no MuJoCo setting up to 64 steps a period is within the tolerance";
  return best_s != 0.0;
}

// One row of the table; false (message printed) when MuJoCo refuses the arm.
bool row(const std::string& name, const mrm::sim::PlantParams& p, double period,
         const Settings& s) {
  const int periods = static_cast<int>(s.agree_s / period + 0.5);
  mrm::sim::PlantParams fine_p = p;
  fine_p.integrator = mrm::sim::Integrator::kRk4;
  fine_p.substeps_per_cycle = kFineSteps;
  const Trajectory plant = mrm::mujoco_peer::plant_trajectory(p, period, periods, s.amplitude);
  const Trajectory plant_fine =
      mrm::mujoco_peer::plant_trajectory(fine_p, period, periods, s.amplitude);
  MjcfOptions fine_o;
  fine_o.armature = true;
  fine_o.timestep_s = period / kFineSteps;
  std::string error;
  const Trajectory mj_fine =
      mrm::mujoco_peer::mujoco_trajectory(p, fine_o, period, periods, s.amplitude, &error);
  const double plant_error = max_deviation(plant, plant_fine);
  const double tolerance = s.tolerance > 0.0 ? s.tolerance : plant_error;
  Choice c;
  if (mj_fine.q.empty() || !choose(p, period, periods, s, tolerance, mj_fine, &c, &error)) {
    std::fprintf(stderr, "mrm-peer-bench: %s: %s\n", name.c_str(), error.c_str());
    return false;
  }
  MjcfOptions o;
  o.armature = true;
  o.integrator = c.integrator;
  o.timestep_s = period / c.steps;
  const Trajectory mj =
      mrm::mujoco_peer::mujoco_trajectory(p, o, period, periods, s.amplitude, &error);
  const int cost_periods = static_cast<int>(s.cost_s / period + 0.5);
  const mrm::mujoco_peer::Cost cost =
      mrm::mujoco_peer::cpu_cost(p, o, period, cost_periods, s.amplitude, s.repeats);
  const char* integ = p.integrator == mrm::sim::Integrator::kRk4 ? "rk4" : "rosenbrock2";
  double size = 0.0;
  for (size_t k = 0; k < plant_fine.q.size(); ++k) {
    const double q0 = k % p.n == 0 ? -M_PI / 2 : 0.0;  // from hanging straight down
    size = std::fmax(size, std::fabs(plant_fine.q[k] - q0));
  }
  std::printf(
      "| %s | %d | %.2f | %s x%d | %.1e | %s x%d | %.1e | %.1e | %.1e | %.3g | %.3g | %.2f |\n",
      name.c_str(), p.n, size, integ, p.substeps_per_cycle, plant_error, c.integrator, c.steps,
      c.error, max_deviation(mj, plant), max_deviation(mj_fine, plant_fine), cost.plant_s,
      cost.mujoco_s, cost.mujoco_s / cost.plant_s);
  std::fflush(stdout);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The project's plant beside MuJoCo on the same arms: agreement and cost"};
  std::vector<std::string> configs;
  Settings s;
  app.add_option("--config", configs,
                 "bench file (repeatable; default the source tree's config/bench_2joint.yaml, "
                 "config/chain_6joint.yaml, config/family/j7_chain_fric_low.yaml)")
      ->check(mrm::cli::input_file(false));
  using mrm::cli::add_number;
  add_number(&app, "--agree-seconds", &s.agree_s, {0, 600, "s", true},
             "simulated seconds of the trajectories compared")
      ->capture_default_str();
  add_number(&app, "--cost-seconds", &s.cost_s, {0, 3600, "s", true},
             "simulated seconds of each timed run")
      ->capture_default_str();
  add_number(&app, "--repeats", &s.repeats, {1, 101, "runs"},
             "timed runs of each simulator (alternating; the median counts)")
      ->capture_default_str();
  add_number(&app, "--tolerance", &s.tolerance, {0, 1, "rad"},
             "MuJoCo's largest |q| error against its own fine solution (0: the plant's own "
             "error against its fine solution on the same arm, the same accuracy)")
      ->capture_default_str();
  add_number(&app, "--amplitude", &s.amplitude, {0, 10, "Nm"},
             "the open-loop motor torques' amplitude")
      ->capture_default_str();
  MRM_CLI_PARSE(app, argc, argv);
  if (configs.empty()) {  // the source tree's, beside the build folder (build/..)
    std::error_code ec;
    const std::filesystem::path root =
        std::filesystem::read_symlink("/proc/self/exe", ec).parent_path().parent_path();
    for (const char* f : {"config/bench_2joint.yaml", "config/chain_6joint.yaml",
                          "config/family/j7_chain_fric_low.yaml"}) {
      configs.push_back((root / f).string());
    }
  }
  std::printf(
      "| arm | joints | motion [rad] | plant | plant error [rad] | MuJoCo | MuJoCo error "
      "[rad] | "
      "MuJoCo vs plant [rad] | model gap [rad] | plant [CPU s/s] | MuJoCo [CPU s/s] | "
      "MuJoCo / plant |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool ok = true;
  for (const std::string& path : configs) {
    mrm::sim::BenchConfig bench;
    std::string error;
    mrm::config::LoadOptions load;
    load.family_margins = false;  // the plant only: no gains run here
    if (!mrm::config::load_bench(path, &bench, &error, load)) {
      std::fprintf(stderr, "mrm-peer-bench: %s\n", error.c_str());
      return mrm::cli::kUsage;
    }
    mrm::sim::PlantParams spatial = bench.plant;
    for (int i = 1; i < spatial.n; i += 2)
      spatial.joints[i].axis = mrm::sim::JointAxis::kPerpendicular;
    const std::string base = path.substr(path.find_last_of('/') + 1);
    ok = row(base + " planar", bench.plant, bench.period_s, s) && ok;
    ok = row(base + " spatial", spatial, bench.period_s, s) && ok;
  }
  return ok ? 0 : 1;
}
