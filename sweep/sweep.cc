// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/ranges.h"
#include "lab/selection.h"
#include "sim_bus/metrics_report.h"
#include "sweep/before_fault.h"
#include "sweep/known_failures.h"
#include "sweep/member_list.h"
#include "sweep/sweep_plot.h"
#include "sweep/sweep_progress.h"
#include "sweep/sweep_summary.h"

namespace mrm::lab {

namespace fs = std::filesystem;

namespace {

// The criteria's options, the same on `sweep --check` and `check`.
void add_check_options(CLI::App* app, CheckOptions* c) {
  cli::add_number(app, "--osc-bound", &c->osc_bound_rad_s, {0, 100, "rad/s", true},
                  "(a): largest ADRC osc_quiet_rms_rad_s allowed")
      ->capture_default_str();
  app->add_option("--known-failures", c->known_failures,
                  "file of known failures ('bench situation joint criterion baseline "
                  "figure<=ceiling  # reason', baselines' only), reported KNOWN under their "
                  "ceilings; a listed one that passes fails the check")
      ->check(CLI::ExistingFile);
}

}  // namespace

SweepCommands add_sweep_commands(CLI::App* app, SweepOptions* o) {
  SweepCommands c;
  CLI::App* s = app->add_subcommand(
      "sweep",
      "Run situations x controllers over a set of bench files, in parallel; metrics only. "
      "Writes DIR/summary.json, DIR/sweep.md, DIR/sweep.png and prints one table; --check "
      "evaluates the module family's acceptance criteria on it (exit 1 on a FAIL).");
  s->add_option("--configs", o->configs, "bench files, comma-separated")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  s->add_option("--family", o->family,
                "a folder: every *.yaml in it with a top-level 'bench' key (e.g. config/family)")
      ->check(CLI::ExistingDirectory);
  CLI::Option* ex =
      s->add_option("--exclude-file", o->exclude_file,
                    "file of --family members to leave out ('member  # why' a line, e.g. "
                    "config/family/open_members.txt); printed as LEFT OUT, their known "
                    "failures not checked; a name that is no member is an error")
          ->check(CLI::ExistingFile);
  s->add_option("--only-file", o->only_file,
                "file of --family members ('member  # why' a line): sweep only those (and the "
                "reference), the complement of --exclude-file")
      ->check(CLI::ExistingFile)
      ->excludes(ex);
  s->add_option("--reference", o->reference,
                "the reference bench, run with the sweep: criterion (d) compares every joint "
                "with its largest ADRC quiet max|ev|")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  s->add_option("--situation", o->situation, "delighting | sadness | fusion | all")
      ->capture_default_str();
  s->add_option("--controller", o->controller, "adrc | baseline-sgn | baseline-sat | all")
      ->capture_default_str();
  cli::add_number(s, "--duration", &o->duration_s, cli::kRunSeconds,
                  "simulated seconds per run (default: the situation's, 120 s)");
  s->add_option("--seed", o->seed, "seed for every run (default: each situation's)");
  cli::add_number(s, "--jobs", &o->jobs, {1, 256, "runs"},
                  "runs in parallel (default: the number of cores)");
  s->add_option("--out", o->out_dir, "output folder")
      ->capture_default_str()
      ->check(cli::output_folder());
  s->add_flag("--series", o->series,
              "also write each run's CSV time series to DIR/series/<bench>/ (slower)");
  s->add_flag("--quiet", o->quiet, "no progress display");
  s->add_flag("--check", o->check,
              "evaluate the acceptance criteria on the summary: PASS/FAIL per bench, situation, "
              "joint; exit 1 on any FAIL");
  add_check_options(s, &o->check_options);
  c.sweep = s;

  CLI::App* k = app->add_subcommand(
      "check",
      "Evaluate the family's acceptance criteria on a sweep's summary.json (as sweep --check "
      "does): PASS/FAIL per bench, situation and joint; exit 1 on any FAIL, 2 on bad input.");
  k->add_option("summary", o->summary, "DIR/summary.json written by mrm-lab sweep")
      ->required()
      ->check(CLI::ExistingFile);
  add_check_options(k, &o->check_options);
  k->add_option("--reference", o->check_options.reference,
                "the reference bench's path (default: the one the sweep marked)");
  c.check = k;
  return c;
}

namespace {

std::string same_file_key(const std::string& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c.string();
}

}  // namespace

bool family_benches(const std::string& dir, bool quiet, std::vector<std::string>* out,
                    std::string* error) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    try {
      if (YAML::LoadFile(f)["bench"]) {
        out->push_back(f);
      } else if (!quiet) {
        std::fprintf(stderr, "mrm-lab sweep: %s: no top-level 'bench' key: not a bench, skipped\n",
                     f.c_str());
      }
    } catch (const YAML::Exception& e) {
      *error = f + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
      return false;
    }
  }
  if (out->empty()) {
    *error = "--family " + dir + ": no bench file (*.yaml with a 'bench' key) in it";
    return false;
  }
  return true;
}

namespace {

// Rough cost of a run for scheduling (longest first) and the ETA: the plant
// dominates, per substep and joint, growing with the chain (the mass matrix),
// twice the state for the spring sensor.
double run_weight(const sim::BenchConfig& b, double duration) {
  const double n = b.plant.n;
  const double state = b.plant.sensor_model == sim::SensorModel::kSpring ? 2.0 : 1.0;
  return duration * n * (1.0 + 0.3 * b.plant.substeps_per_cycle * state * std::max(1.0, n / 3));
}

// Runs every run, in parallel threads, longest (by weight) first so the
// last to finish are short and the cores stay busy.
void execute(const std::vector<SweepBench>& benches, const SweepOptions& o, int max_jobs,
             const std::vector<double>& weight, std::vector<SweepRun>* runs_out) {
  std::vector<SweepRun>& runs = *runs_out;
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return weight[a] > weight[b]; });
  double total_weight = 0;
  for (double w : weight) total_weight += w;
  const int jobs = std::max(1, std::min<int>(max_jobs, static_cast<int>(runs.size())));

  // Threads, not processes: run_lockstep keeps all its state in the run
  // (plant, modules, endpoint, metrics); the firmware and sim_bus have no
  // mutable globals (constant tables only), and the one in the config loader
  // (its loop-analysis cache) is used only while loading, above, before any
  // thread starts; the benches are only read from here on. tests/sweep checks
  // that --jobs 1 and 2 agree bit for bit.
  SweepProgress progress(runs.size(), total_weight, jobs, isatty(fileno(stderr)) != 0, o.quiet);
  std::atomic<size_t> next{0};
  std::mutex done_mu;
  std::condition_variable done_cv;
  std::vector<std::thread> pool;
  for (int w = 0; w < jobs; ++w) {
    pool.emplace_back([&, w] {
      for (;;) {
        const size_t i = next.fetch_add(1);
        if (i >= order.size()) break;
        SweepRun& run = runs[order[i]];
        const SweepBench& b = benches[run.bench];
        const std::string label =
            b.name + "/" + run.situation + "/" + control::to_string(run.controller);
        progress.start(w, label, weight[order[i]]);
        sim::RunSpec spec;
        spec.bench = &b.config;
        spec.situation = &b.config.situations.at(run.situation);
        spec.controller = run.controller;
        spec.seed = o.seed ? o.seed : spec.situation->seed;
        spec.duration_s = run.duration_s > 0 ? run.duration_s : o.duration_s;
        if (o.series && run.duration_s <= 0) {  // a window's rerun writes none
          spec.csv_path = (fs::path(o.out_dir) / "series" / b.name /
                           (run.situation + "_" + control::to_string(run.controller) + ".csv"))
                              .string();
        }
        spec.progress = [&progress, w](double t, double d) { progress.update(w, t / d); };
        spec.progress_every = 1000;
        run.result = sim::run_lockstep(spec);
        char line[256];
        std::snprintf(line, sizeof line, "%s: %.0f s simulated in %.2f s wall (x%.0f)%s",
                      label.c_str(), run.result.simulated_s, run.result.wall_s,
                      run.result.realtime_factor, run.result.ok ? "" : " FAILED");
        progress.finish(w, line);
        done_cv.notify_all();
      }
    });
  }
  {
    std::unique_lock<std::mutex> lock(done_mu);
    while (!progress.done()) {
      done_cv.wait_for(lock, std::chrono::milliseconds(250));
      progress.draw();
    }
  }
  for (std::thread& t : pool) t.join();
  progress.clear();
}

}  // namespace

int run_check(const SweepOptions& o) { return check_summary_file(o.summary, o.check_options); }

int run_sweep(const SweepOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  std::string error;
  // The bench list: the reference first, then --configs, then --family;
  // each file once.
  std::vector<std::string> paths = {o.reference};
  paths.insert(paths.end(), o.configs.begin(), o.configs.end());
  if (!o.family.empty() && !family_benches(o.family, o.quiet, &paths, &error)) {
    std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
    return 2;
  }
  std::map<std::string, std::string> left_out;  // member -> why
  if (!o.exclude_file.empty() || !o.only_file.empty()) {
    if (o.family.empty()) {
      std::fprintf(stderr,
                   "mrm-lab sweep: --exclude-file/--only-file select --family members: "
                   "give --family\n");
      return 2;
    }
    std::vector<std::string> members;
    for (size_t i = 1 + o.configs.size(); i < paths.size(); ++i) {
      members.push_back(fs::path(paths[i]).stem().string());
    }
    const bool only = !o.only_file.empty();
    MemberList listed;
    if (!load_member_list(only ? "--only-file" : "--exclude-file",
                          only ? o.only_file : o.exclude_file, members, &listed, &error)) {
      std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
      return 2;
    }
    if (only && listed.empty()) {  // the open members' list once every claim is met
      std::fprintf(stderr, "mrm-lab sweep: --only-file %s lists no member: nothing to check\n",
                   o.only_file.c_str());
      return 0;
    }
    std::vector<std::string> kept(paths.begin(), paths.begin() + 1 + o.configs.size());
    for (size_t i = 1 + o.configs.size(); i < paths.size(); ++i) {
      const std::string m = fs::path(paths[i]).stem().string();
      const bool out = only ? !listed.count(m) : listed.count(m) > 0;
      if (!out) {
        kept.push_back(paths[i]);
      } else if (!only) {
        left_out[m] = listed.at(m);
        std::fprintf(stderr, "mrm-lab sweep: LEFT OUT (--exclude-file %s): %s: %s\n",
                     o.exclude_file.c_str(), m.c_str(), listed.at(m).c_str());
      } else {
        left_out[m] = "not in --only-file " + o.only_file;
      }
    }
    if (only) {
      for (const auto& [m, why] : listed) {
        std::fprintf(stderr, "mrm-lab sweep: ONLY (--only-file %s): %s: %s\n", o.only_file.c_str(),
                     m.c_str(), why.c_str());
      }
    }
    paths = kept;
  }
  if (paths.size() == 1) {
    std::fprintf(stderr, "mrm-lab sweep: nothing to sweep: give --configs and/or --family\n");
    return 2;
  }
  std::vector<SweepBench> benches;
  std::map<std::string, std::string> seen, names;  // canonical path -> path; name -> path
  for (const std::string& p : paths) {
    if (seen.count(same_file_key(p))) continue;
    seen[same_file_key(p)] = p;
    SweepBench b;
    b.path = p;
    b.name = fs::path(p).stem().string();
    b.reference = benches.empty();
    if (names.count(b.name)) {
      std::fprintf(stderr, "mrm-lab sweep: %s and %s: two benches named %s (the table's key)\n",
                   names[b.name].c_str(), p.c_str(), b.name.c_str());
      return 2;
    }
    names[b.name] = p;
    if (!config::load_bench(p, &b.config, &error)) {
      std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
      return 2;
    }
    benches.push_back(std::move(b));
  }
  // The same situations on every bench (they share situations.yaml).
  const std::vector<std::string> sits =
      expand_all(o.situation, situation_order(benches.front().config));
  for (const SweepBench& b : benches) {
    for (const std::string& s : sits) {
      if (!b.config.situations.count(s)) {
        std::fprintf(stderr, "mrm-lab sweep: --situation %s: not a situation of %s\n", s.c_str(),
                     b.path.c_str());
        return 2;
      }
    }
  }
  std::vector<std::string> ctls;
  std::vector<control::ControllerKind> kinds;
  if (!parse_controllers(o.controller, &ctls, &kinds, &error)) {
    std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
    return 2;
  }
  if (o.check && (std::find(ctls.begin(), ctls.end(), "adrc") == ctls.end() ||
                  std::find(ctls.begin(), ctls.end(), "baseline-sgn") == ctls.end())) {
    std::fprintf(stderr,
                 "mrm-lab sweep: --check compares adrc with baseline-sgn: --controller %s runs "
                 "not both\n",
                 o.controller.c_str());
    return 2;
  }
  if (o.check) {  // a refused known failure before the runs, not after them
    KnownFailures known;
    if (!load_known_failures(o.check_options.known_failures, &known, &error)) {
      std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
      return 2;
    }
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "mrm-lab sweep: --out %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 2;
  }

  // The runs, in table order; executed longest first so the last ones to
  // finish are short and the cores stay busy.
  std::vector<SweepRun> runs;
  std::vector<double> weight;
  for (size_t b = 0; b < benches.size(); ++b) {
    for (const std::string& s : sits) {
      for (control::ControllerKind k : kinds) {
        SweepRun r;
        r.bench = b;
        r.situation = s;
        r.controller = k;
        runs.push_back(r);
        const double d =
            o.duration_s > 0 ? o.duration_s : benches[b].config.situations.at(s).duration_s;
        weight.push_back(run_weight(benches[b].config, d));
      }
    }
  }
  const int jobs = std::max(
      1, std::min<int>(o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()),
                       static_cast<int>(runs.size())));
  if (o.series) {
    for (const SweepBench& b : benches)
      fs::create_directories(fs::path(o.out_dir) / "series" / b.name, ec);
  }
  execute(benches, o, jobs, weight, &runs);
  // Where every baseline faulted, ADRC and the one that ran longest again,
  // over the window before its fault (before_fault.h): --check compares them.
  std::vector<SweepRun> windows;
  if (o.check) {
    windows = before_fault_runs(runs, 2.0 * sim::MetricsOptions{}.settle_s);
    std::vector<double> window_weight;
    for (const SweepRun& w : windows) {
      window_weight.push_back(run_weight(benches[w.bench].config, w.duration_s));
    }
    if (!windows.empty()) execute(benches, o, jobs, window_weight, &windows);
  }
  SweepMeta meta;
  meta.situations = sits;
  meta.controllers = ctls;
  meta.duration_s = o.duration_s;
  meta.seed = o.seed;
  meta.jobs = jobs;
  meta.settle_s = sim::MetricsOptions{}.settle_s;
  meta.left_out = left_out;
  meta.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const nlohmann::json summary = sweep_summary(benches, runs, meta, windows);
  const fs::path out(o.out_dir);
  if (!write_file_atomic((out / "summary.json").string(), summary.dump(2) + "\n", &error) ||
      !write_file_atomic((out / "sweep.md").string(), sweep_markdown(summary), &error)) {
    std::fprintf(stderr, "mrm-lab sweep: %s\n", error.c_str());
    return 1;
  }
  const bool plotted = write_sweep_plot(summary, o.out_dir, &error);
  std::fputs(sweep_table(summary).c_str(), stdout);
  int failed = 0;
  for (const std::vector<SweepRun>* list : {&runs, &windows}) {
    for (const SweepRun& r : *list) {
      const std::string label =
          benches[r.bench].name + "/" + r.situation + "/" + control::to_string(r.controller);
      if (!r.result.ok) {
        std::fprintf(stderr, "mrm-lab sweep: %s: %s\n", label.c_str(), r.result.error.c_str());
        ++failed;
      }
    }
  }
  for (const nlohmann::json& r : summary.at("runs")) {
    for (const auto& w : r.at("warnings")) {
      std::fprintf(stderr, "mrm-lab sweep: %s/%s/%s: WARNING: %s\n",
                   r.at("bench").get<std::string>().c_str(),
                   r.at("situation").get<std::string>().c_str(),
                   r.at("controller").get<std::string>().c_str(), w.get<std::string>().c_str());
    }
  }
  if (!plotted) std::fprintf(stderr, "mrm-lab sweep: WARNING: no sweep.png: %s\n", error.c_str());
  std::printf(
      "%zu runs on %zu benches in %s wall with %d jobs; wrote %s/summary.json, sweep.md%s\n",
      runs.size(), benches.size(), format_duration(meta.wall_s).c_str(), jobs, o.out_dir.c_str(),
      plotted ? ", sweep.png" : "");
  if (failed) return 1;
  if (!o.check) return 0;
  CheckOutcome outcome;
  CheckOptions co = o.check_options;
  co.reference = o.reference;
  if (!check_summary(summary, co, &outcome, &error)) {
    std::fprintf(stderr, "mrm-lab sweep: --check: %s\n", error.c_str());
    return 2;
  }
  std::fputs(outcome.report.c_str(), stdout);
  return outcome.accepted() ? 0 : 1;
}

}  // namespace mrm::lab
