// SPDX-License-Identifier: Apache-2.0
// mrm-lab: runs the emotional-pHRI situations with the joint controllers.
//   mrm-lab run --situation all --controller all --out results/
//   mrm-lab params            (the controller parameter table, with units)
//   mrm-lab sweep --family config/family --check   (many benches; sweep/sweep.h)
//   mrm-lab loss --rate 0.01 --seeds 50   (random frame loss in-process; loss_sweep.h)
//   mrm-lab torque-need --config F        (the motors' need for the trajectories)
//   mrm-lab interaction --seeds 20        (contact detection scored; interaction_cmd.h)
// Exit: 0 done, 1 a run failed, 2 bad input, 128 + signal when SIGHUP, SIGINT
// or SIGTERM stopped it (every process it started is stopped first).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "bench_config/params_markdown.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "cli/ranges.h"
#include "cli/resources.h"
#include "hal/stop_signals.h"
#include "lab/bus_check.h"
#include "lab/bus_run.h"
#include "lab/selection.h"
#include "sim_bus/metrics.h"
#include "sim_bus/metrics_report.h"
#include "sweep/sweep.h"
#include "tools/mrm_lab/identify_cmd.h"
#include "tools/mrm_lab/interaction_cmd.h"
#include "tools/mrm_lab/loss_sweep.h"
#include "tools/mrm_lab/torque_need_cmd.h"
#include "tools/mrm_lab/tune_cmd.h"

namespace {

std::atomic<bool>& g_interrupted = mrm::stop_flag();

std::string own_dir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mrm-lab: decentralized robust ADRC of a modular robot manipulator, run against "
      "the paper's emotional-pHRI situations on a simulated bench."};
  app.require_subcommand(1);

  std::string situation = "all", controller = "all", config = mrm::config::default_bench_config(),
              out_dir = "results";
  double duration = -1.0;
  uint64_t seed = 0;
  bool quiet = false, no_series = false;
  std::string bus = "inproc", overload = "refuse", sim_args;
  CLI::App* run = app.add_subcommand("run",
                                     "Run situations x controllers; write CSV time series, "
                                     "DIR/metrics.json and print a table.");
  run->add_option("--situation", situation,
                  "delighting | sadness | fusion | all (or any situation "
                  "of the config)")
      ->capture_default_str();
  run->add_option("--controller", controller, "adrc | baseline-sgn | baseline-sat | all")
      ->capture_default_str();
  run->add_option("--config", config,
                  "bench file (YAML); it names its conditions and situations files")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  mrm::cli::add_number(run, "--duration", &duration, mrm::cli::kRunSeconds,
                       "simulated seconds per run (default: the situation's, 120 s)");
  run->add_option("--seed", seed,
                  "seed of sensor noise and disturbances (default: the situation's)");
  run->add_option("--out", out_dir,
                  "output folder for <situation>_<controller>.csv and metrics.json")
      ->capture_default_str()
      ->check(mrm::cli::output_folder());
  run->add_option("--bus", bus,
                  "inproc (in one process, the default) or the CAN interface(s) of the "
                  "bench's bus(es), e.g. vcan0, or vcan0,vcan1 for a bench with two "
                  "(bus.buses; needs mrm-sim, mrm-joint and mrm-master)")
      ->capture_default_str();
  run->add_option("--overload", overload,
                  "with --bus: a bench whose traffic is above its bus.load_limit on a bus "
                  "(mrm-trace busload --config) is refused, or run with a warning")
      ->capture_default_str()
      ->check(mrm::cli::one_of({"refuse", "warn"}));
  run->add_option("--sim-args", sim_args,
                  "with --bus: more arguments for mrm-sim, one string split at spaces (its "
                  "fault injection, e.g. \"--inject-joint 1 --inject-kind frozen --inject-from "
                  "300 --inject-cycles 100\")");
  run->add_flag("--quiet", quiet, "no progress display");
  run->add_flag("--no-series", no_series,
                "metrics only: no <situation>_<controller>.csv (faster; in-process only)");
  CLI::App* params = app.add_subcommand("params",
                                        "Print every controller parameter with its unit, "
                                        "range and default (Markdown).");
  mrm::lab::SweepOptions sweep;
  sweep.reference = mrm::config::default_bench_config();
  const mrm::lab::SweepCommands sweep_cmds = mrm::lab::add_sweep_commands(&app, &sweep);
  mrm::lab::LossOptions loss;
  CLI::App* loss_cmd = mrm::lab::add_loss_command(&app, &loss);
  mrm::lab::TorqueNeedOptions need;
  CLI::App* need_cmd = mrm::lab::add_torque_need_command(&app, &need);
  mrm::lab::IdentifyOptions identify;
  CLI::App* identify_cmd = mrm::lab::add_identify_command(&app, &identify);
  mrm::lab::TuneOptions tune;
  CLI::App* tune_cmd = mrm::lab::add_tune_command(&app, &tune);
  mrm::lab::InteractionOptions interaction;
  CLI::App* interaction_cmd = mrm::lab::add_interaction_command(&app, &interaction);
  app.footer(
      "Exit status: 0 done, 1 a run or a check failed, 2 bad input, 128 + signal when SIGHUP, "
      "SIGINT or SIGTERM stopped it (every process it started is stopped first).");
  MRM_CLI_PARSE(app, argc, argv);
  if (identify_cmd->parsed()) return mrm::lab::run_identify(identify);
  if (tune_cmd->parsed()) return mrm::lab::run_tune(tune);
  if (interaction_cmd->parsed()) {
    interaction.command = "mrm-lab";
    for (int i = 1; i < argc; ++i) interaction.command += std::string(" ") + argv[i];
    return mrm::lab::run_interaction(interaction);
  }
  if (loss_cmd->parsed()) return mrm::lab::run_loss(loss);
  if (need_cmd->parsed()) return mrm::lab::run_torque_need(need);
  if (sweep_cmds.sweep->parsed()) return mrm::lab::run_sweep(sweep);
  if (sweep_cmds.check->parsed()) return mrm::lab::run_check(sweep);

  if (params->parsed()) {
    std::fputs(mrm::config::joint_control_params_markdown().c_str(), stdout);
    return 0;
  }

  mrm::sim::BenchConfig bench;
  std::string error;
  if (!mrm::config::load_bench(config, &bench, &error)) {
    std::fprintf(stderr, "mrm-lab: %s\n", error.c_str());
    return 2;
  }
  if (duration > 0 && std::llround(duration / bench.period_s) == 0) {
    // No cycle would run: all-zero metrics would read as a perfect run.
    std::fprintf(stderr, "mrm-lab: --duration %g s: shorter than one control period (%g s)\n",
                 duration, bench.period_s);
    return 2;
  }
  {
    // One run at a time holds its records: the longest one asked for.
    double longest_s = duration;
    for (const auto& kv : bench.situations) {
      if (duration <= 0 && kv.second.duration_s > longest_s) longest_s = kv.second.duration_s;
    }
    const auto cycles = static_cast<uint64_t>(std::llround(longest_s / bench.period_s));
    if (!mrm::cli::run_fits_in_memory(
            "mrm-lab", longest_s,
            static_cast<double>(mrm::sim::MetricsAccumulator::bytes_kept(cycles, bench.n()))))
      return 2;
  }
  const std::vector<std::string> sits =
      mrm::lab::expand_all(situation, mrm::lab::situation_order(bench));
  for (const auto& s : sits) {
    if (!bench.situations.count(s)) {
      std::fprintf(stderr, "mrm-lab: --situation %s: not a situation of %s\n", s.c_str(),
                   config.c_str());
      return 2;
    }
  }
  if (no_series && bus != "inproc") {
    std::fprintf(stderr, "mrm-lab: --no-series: only with --bus inproc (a bus run writes CSV)\n");
    return 2;
  }
  if (!sim_args.empty() && bus == "inproc") {
    std::fprintf(stderr, "mrm-lab: --sim-args: only with --bus (they are mrm-sim's)\n");
    return 2;
  }
  std::vector<std::string> sim_extra;
  for (size_t i = 0; i < sim_args.size();) {
    const size_t j = std::min(sim_args.find(' ', i), sim_args.size());
    if (j > i) sim_extra.push_back(sim_args.substr(i, j - i));
    i = j + 1;
  }
  std::vector<std::string> ifaces;
  if (bus != "inproc") {
    if (!mrm::lab::bench_interfaces(bench, bus, &ifaces, &error)) {
      std::fprintf(stderr, "mrm-lab: %s\n", error.c_str());
      return 2;
    }
    if (!mrm::lab::bus_load_allowed(
            bench, config, ifaces,
            overload == "warn" ? mrm::lab::Overload::kWarn : mrm::lab::Overload::kRefuse)) {
      return 2;
    }
  }
  std::vector<std::string> ctls;
  std::vector<mrm::control::ControllerKind> kinds;
  if (!mrm::lab::parse_controllers(controller, &ctls, &kinds, &error)) {
    std::fprintf(stderr, "mrm-lab: %s\n", error.c_str());
    return 2;
  }
  mrm::install_stop_handlers();
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "mrm-lab: --out %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  const bool tty = isatty(fileno(stderr)) && !quiet;
  std::vector<mrm::sim::RunResult> results;
  for (const auto& s : sits) {
    for (mrm::control::ControllerKind k : kinds) {
      mrm::sim::RunSpec spec;
      spec.bench = &bench;
      spec.situation = &bench.situations.at(s);
      spec.controller = k;
      spec.seed = seed ? seed : spec.situation->seed;
      spec.duration_s = duration;
      if (!no_series) spec.csv_path = out_dir + "/" + s + "_" + mrm::control::to_string(k) + ".csv";
      const std::string label = s + "/" + mrm::control::to_string(k);
      if (tty) {
        spec.progress = [&label](double t, double d) {
          std::fprintf(stderr, "\r  %-26s %6.1f / %.0f s", label.c_str(), t, d);
        };
      }
      mrm::sim::RunResult r;
      if (bus == "inproc") {
        r = mrm::sim::run_lockstep(spec);
      } else {
        mrm::lab::BusRunSpec b;
        b.ifaces = ifaces;
        b.joint_bus.assign(static_cast<size_t>(bench.plant.n), 0);
        for (size_t i = 0; i < bench.bus.buses.size(); ++i) {
          for (int j : bench.bus.buses[i].joints)
            b.joint_bus[static_cast<size_t>(j - 1)] = static_cast<int>(i);
        }
        b.config_path = config;
        b.situation = s;
        b.controller = mrm::control::to_string(k);
        b.duration_s = duration;
        b.seed = seed;
        b.out_dir = out_dir;
        b.bin_dir = own_dir();
        b.joints = bench.plant.n;
        b.sim_extra = sim_extra;
        if (bench.bus.authenticate) b.key_record = &bench.bus.keys;
        b.interrupted = &g_interrupted;
        if (tty) std::fprintf(stderr, "\r  %-26s running on %s ...", label.c_str(), bus.c_str());
        r.ok = mrm::lab::run_on_bus(b, &r, &r.error);
      }
      if (g_interrupted.load()) {
        std::fprintf(stderr, "\nmrm-lab: stopped by %s; every process it started is stopped\n",
                     mrm::stop_signal_name());
        return mrm::stop_exit_status();
      }
      if (tty) std::fprintf(stderr, "\r%60s\r", "");
      if (!r.ok) {
        std::fprintf(stderr, "mrm-lab: %s: %s\n", label.c_str(), r.error.c_str());
        return 1;
      }
      for (const std::string& w : r.warnings) {
        std::fprintf(stderr, "mrm-lab: %s: WARNING: %s\n", label.c_str(), w.c_str());
      }
      if (!quiet) {
        std::fprintf(stderr, "  %-26s done: %.0f s simulated in %.2f s wall (x%.0f)\n",
                     label.c_str(), r.simulated_s, r.wall_s, r.realtime_factor);
      }
      results.push_back(std::move(r));
    }
  }
  mrm::lab::RunContext ctx;
  ctx.bus = bus;
  ctx.bench = &bench;
  if (!mrm::lab::write_metrics_json(out_dir + "/metrics.json", results, ctx, &error)) {
    std::fprintf(stderr, "mrm-lab: %s\n", error.c_str());
    return 1;
  }
  std::fputs(mrm::lab::metrics_table(results).c_str(), stdout);
  std::printf("wrote %s/metrics.json and %zu time series\n", out_dir.c_str(),
              no_series ? size_t{0} : results.size());
  return 0;
}
