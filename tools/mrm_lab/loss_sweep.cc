// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/loss_sweep.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/ranges.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

CLI::App* add_loss_command(CLI::App* app, LossOptions* o) {
  o->config = config::default_bench_config();
  CLI::App* l = app->add_subcommand(
      "loss",
      "In-process bench under seeded random frame loss, one run per seed: tracking "
      "against the clean run (experiments; the bus's own is tools/fault-matrix).");
  l->add_option("--config", o->config, "bench file (YAML)")
      ->capture_default_str()
      ->check(cli::input_file(false));
  l->add_option("--situation", o->situation, "situation of the config")->capture_default_str();
  cli::add_choice(l, "--controller", &o->controller, {"adrc", "baseline-sgn", "baseline-sat"},
                  "the joints' control law")
      ->capture_default_str();
  cli::add_number(l, "--duration", &o->duration_s, cli::kRunSeconds, "simulated seconds per run")
      ->capture_default_str();
  cli::add_number(l, "--rate", &o->rate, {0, 1, "", false, "a probability"},
                  "probability that a frame of a chosen kind is lost")
      ->capture_default_str();
  l->add_option("--kinds", o->kinds, "the frames that may be lost: sync, sensor, command")
      ->capture_default_str();
  l->add_option("--first-seed", o->first_seed, "loss seed of the first run")->capture_default_str();
  cli::add_number(l, "--seeds", &o->seeds, {1, 100000, "runs"}, "runs (loss seeds first-seed ...)")
      ->capture_default_str();
  cli::add_number(l, "--from-cycle", &o->from_cycle, {0, 4294967295.0, "cycles"},
                  "first SYNC counter whose frames may be lost")
      ->capture_default_str();
  cli::add_number(l, "--window-from", &o->window_from_s, {0, cli::kRunSeconds.max, "s"},
                  "tracking window start")
      ->capture_default_str();
  cli::add_number(l, "--window-to", &o->window_to_s, {0, cli::kRunSeconds.max, "s", true},
                  "tracking window end (default: the run's end)");
  l->add_option("--plant-seed", o->plant_seed, "sensor noise seed (default: the situation's)");
  l->add_flag("!--no-per-seed", o->per_seed, "print the spread only, not every seed's row");
  return l;
}

namespace {

struct Track {
  double max_e[sim::kMaxJoints] = {}, sum_e2[sim::kMaxJoints] = {};
  uint64_t n = 0;
  double rms(int j) const { return n ? std::sqrt(sum_e2[j] / static_cast<double>(n)) : 0.0; }
};

bool parse_kinds(const std::string& kinds, sim::FrameLossSpec* s, double rate, std::string* err) {
  std::stringstream ss(kinds);
  std::string k;
  bool any = false;
  while (std::getline(ss, k, ',')) {
    if (k == "sync")
      s->sync = rate;
    else if (k == "sensor")
      s->sensor = rate;
    else if (k == "command")
      s->command = rate;
    else {
      *err = "--kinds: '" + k + "' is not sync, sensor or command";
      return false;
    }
    any = true;
  }
  if (!any) *err = "--kinds: empty (sync, sensor, command)";
  return any;
}

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

}  // namespace

int run_loss(const LossOptions& o) {
  sim::BenchConfig bench;
  std::string error;
  if (!config::load_bench(o.config, &bench, &error)) {
    std::fprintf(stderr, "mrm-lab loss: %s\n", error.c_str());
    return 2;
  }
  if (!bench.situations.count(o.situation)) {
    std::fprintf(stderr, "mrm-lab loss: --situation %s: not a situation of %s\n",
                 o.situation.c_str(), o.config.c_str());
    return 2;
  }
  control::ControllerKind kind;
  if (!control::parse_controller_kind(o.controller.c_str(), &kind)) {
    std::fprintf(stderr, "mrm-lab loss: --controller %s: not adrc, baseline-sgn, baseline-sat\n",
                 o.controller.c_str());
    return 2;
  }
  sim::FrameLossSpec loss;
  loss.from_cycle = o.from_cycle;
  if (!parse_kinds(o.kinds, &loss, o.rate, &error)) {
    std::fprintf(stderr, "mrm-lab loss: %s\n", error.c_str());
    return 2;
  }
  const double w_to = o.window_to_s < 0 ? o.duration_s : o.window_to_s;
  if (w_to <= o.window_from_s) {
    std::fprintf(stderr, "mrm-lab loss: --window-to %g: not after --window-from %g\n", w_to,
                 o.window_from_s);
    return 2;
  }
  const sim::Situation& sit = bench.situations.at(o.situation);
  const int n = bench.plant.n;
  auto run = [&](const sim::FrameLossSpec& l, Track* t, sim::RunResult* r) {
    sim::RunSpec spec;
    spec.bench = &bench;
    spec.situation = &sit;
    spec.controller = kind;
    spec.seed = o.plant_seed ? o.plant_seed : sit.seed;
    spec.duration_s = o.duration_s;
    spec.loss = l;
    spec.on_record = [&](const sim::CycleRecord& rec) {
      if (rec.t < o.window_from_s - 1e-9 || rec.t >= w_to - 1e-9) return;
      for (int j = 0; j < n; ++j) {
        const double e = rec.joint[j].q - rec.joint[j].q_des;
        t->max_e[j] = std::max(t->max_e[j], std::fabs(e));
        t->sum_e2[j] += e * e;
      }
      ++t->n;
    };
    *r = sim::run_lockstep(spec);
    if (!r->ok) std::fprintf(stderr, "mrm-lab loss: %s\n", r->error.c_str());
    return r->ok;
  };
  Track clean;
  sim::RunResult rc;
  if (!run(sim::FrameLossSpec{}, &clean, &rc)) return 1;
  std::printf(
      "mrm-lab loss: %s, %s, %g s, loss %g of %s from SYNC %u, window %g-%g s, seeds %llu..%llu\n",
      o.situation.c_str(), o.controller.c_str(), o.duration_s, o.rate, o.kinds.c_str(),
      o.from_cycle, o.window_from_s, w_to, static_cast<unsigned long long>(o.first_seed),
      static_cast<unsigned long long>(o.first_seed + o.seeds - 1));
  std::printf("clean:");
  for (int j = 0; j < n; ++j)
    std::printf("  j%d max|e| %.4f mrad rms %.4f mrad", j + 1, clean.max_e[j] * 1e3,
                clean.rms(j) * 1e3);
  std::printf("\n");
  if (o.per_seed) {
    std::printf("%6s %5s %5s %5s", "seed", "lostY", "lostS", "lostC");
    for (int j = 0; j < n; ++j) std::printf("  j%d held  faults  max x   rms x", j + 1);
    std::printf("\n");
  }
  std::vector<std::vector<double>> rmax(n), rrms(n);
  uint64_t faults = 0;
  for (uint64_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
    sim::FrameLossSpec l = loss;
    l.seed = s;
    Track t;
    sim::RunResult r;
    if (!run(l, &t, &r)) return 1;
    if (o.per_seed)
      std::printf("%6llu %5llu %5llu %5llu", static_cast<unsigned long long>(s),
                  static_cast<unsigned long long>(r.lost.syncs),
                  static_cast<unsigned long long>(r.lost.sensors),
                  static_cast<unsigned long long>(r.lost.commands));
    for (int j = 0; j < n; ++j) {
      const double mx = t.max_e[j] / clean.max_e[j], rm = t.rms(j) / clean.rms(j);
      rmax[j].push_back(mx);
      rrms[j].push_back(rm);
      faults += r.modules[j].faults;
      if (o.per_seed)
        std::printf("  %7llu %6llu %7.2f %7.2f",
                    static_cast<unsigned long long>(r.modules[j].held_cycles),
                    static_cast<unsigned long long>(r.modules[j].faults), mx, rm);
    }
    if (o.per_seed) std::printf("\n");
  }
  std::printf("spread over %llu seeds (ratio to clean: min / median / p90 / max, seeds above 2x)\n",
              static_cast<unsigned long long>(o.seeds));
  for (int j = 0; j < n; ++j) {
    for (int m = 0; m < 2; ++m) {
      const std::vector<double>& v = m == 0 ? rmax[j] : rrms[j];
      const size_t above =
          static_cast<size_t>(std::count_if(v.begin(), v.end(), [](double x) { return x > 2.0; }));
      std::printf("  joint %d %-7s %6.2f %6.2f %6.2f %6.2f  %zu\n", j + 1,
                  m == 0 ? "max|e|" : "rms e", quantile(v, 0), quantile(v, 0.5), quantile(v, 0.9),
                  quantile(v, 1.0), above);
    }
  }
  std::printf("faults latched: %llu\n", static_cast<unsigned long long>(faults));
  return 0;
}

}  // namespace mrm::lab
