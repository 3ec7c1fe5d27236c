// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_lab/interaction_cmd.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/ranges.h"
#include "hal/stop_signals.h"
#include "interaction_eval/report.h"
#include "lab/selection.h"
#include "sweep/sweep.h"

namespace mrm::lab {

CLI::App* add_interaction_command(CLI::App* app, InteractionOptions* o) {
  o->family =
      (std::filesystem::path(config::default_bench_config()).parent_path() / "family").string();
  CLI::App* c = app->add_subcommand(
      "interaction",
      "Contact evaluation in-process: randomised taps, bursts, handshakes, beating, pushes and "
      "half-sines on every family member, situation, disturbance mode and seed; the joints' "
      "contact monitor and the momentum-observer baseline scored against the ground truth "
      "(detection, false alarms per hour of quiet motion, onset latency, confusion). Writes "
      "DIR/interaction.md, .csv, .gp, .png.");
  c->add_option("--family", o->family,
                "a folder: every *.yaml in it with a top-level 'bench' key (config/family)")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  c->add_option("--members", o->members, "members of --family, comma-separated, or all")
      ->capture_default_str();
  c->add_option("--situation", o->situation,
                "situations whose trajectories and condition are run, comma-separated, or all")
      ->capture_default_str();
  c->add_option("--modes", o->modes, "disturbance modes: A, B or A,B")->capture_default_str();
  cli::add_number(c, "--duration", &o->duration_s, {20, 3600, "s", false, "events need room"},
                  "simulated seconds per run")
      ->capture_default_str();
  cli::add_number(c, "--seeds", &o->seeds, {1, 100000, "seeds"},
                  "seeds per member, situation, mode")
      ->capture_default_str();
  c->add_option("--first-seed", o->first_seed, "the first seed")->capture_default_str();
  cli::add_number(c, "--yield-seeds", &o->yield_seeds, {0, 100000, "seeds"},
                  "the first this many seeds again with yielding on: the beating's peak torques "
                  "and the recovery after release, off against on")
      ->capture_default_str();
  cli::add_number(c, "--jobs", &o->jobs, {1, 64, "threads"}, "runs in parallel")
      ->capture_default_str();
  c->add_option("--out", o->out, "output folder")
      ->capture_default_str()
      ->check(cli::output_folder());
  c->add_flag("--rotate-situations", o->rotate_situations,
              "each seed runs one situation in turn (seed k: the k-th, cyclically) instead of "
              "every situation: a third of the runs, every seed's events still new");
  c->add_flag("!--no-picture", o->picture, "no interaction.png (no gnuplot)");
  c->add_flag("--check", o->check, "exit 1 when the monitor misses a target");
  c->add_flag("--quiet", o->quiet, "no progress display");
  return c;
}

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) {
    if (!x.empty()) out.push_back(x);
  }
  return out;
}

struct Member {
  std::string name;
  sim::BenchConfig bench;
};

// The members asked for, loaded; false with *error naming the bad one.
bool load_members(const InteractionOptions& o, std::vector<std::unique_ptr<Member>>* out,
                  std::string* error) {
  std::error_code ec;
  if (!std::filesystem::is_directory(o.family, ec)) {
    *error = "--family " + o.family + ": not a folder (give --family DIR, e.g. config/family)";
    return false;
  }
  std::vector<std::string> files;
  if (!family_benches(o.family, true, &files, error)) return false;
  std::map<std::string, std::string> by_name;
  for (const std::string& f : files) by_name[std::filesystem::path(f).stem().string()] = f;
  std::vector<std::string> names;
  if (o.members == "all") {
    for (const auto& kv : by_name) names.push_back(kv.first);
  } else {
    names = split(o.members);
  }
  if (names.empty()) {
    *error = "--members: empty";
    return false;
  }
  for (const std::string& n : names) {
    if (!by_name.count(n)) {
      *error = "--members " + n + ": not a member of " + o.family;
      return false;
    }
    auto m = std::make_unique<Member>();
    m->name = n;
    if (!config::load_bench(by_name[n], &m->bench, error)) return false;
    out->push_back(std::move(m));
  }
  return true;
}

}  // namespace

int run_interaction(const InteractionOptions& o) {
  const char* me = "mrm-lab interaction";
  std::string error;
  std::vector<std::unique_ptr<Member>> members;
  if (!load_members(o, &members, &error)) {
    std::fprintf(stderr, "%s: %s\n", me, error.c_str());
    return 2;
  }
  const std::vector<std::string> sits =
      o.situation == "all" ? situation_order(members.front()->bench) : split(o.situation);
  for (const auto& m : members) {
    for (const std::string& s : sits) {
      if (!m->bench.situations.count(s)) {
        std::fprintf(stderr, "%s: --situation %s: not a situation of member %s\n", me, s.c_str(),
                     m->name.c_str());
        return 2;
      }
    }
  }
  std::vector<sim::DisturbanceMode> modes;
  for (const std::string& m : split(o.modes)) {
    sim::DisturbanceMode d;
    if (!parse_enum(m.c_str(), &d)) {
      std::fprintf(stderr, "%s: --modes: '%s' is not A or B\n", me, m.c_str());
      return 2;
    }
    modes.push_back(d);
  }
  if (modes.empty() || sits.empty()) {
    std::fprintf(stderr, "%s: --modes and --situation need at least one each\n", me);
    return 2;
  }
  if (o.yield_seeds > o.seeds) {
    std::fprintf(stderr, "%s: --yield-seeds %llu: more than --seeds %llu\n", me,
                 static_cast<unsigned long long>(o.yield_seeds),
                 static_cast<unsigned long long>(o.seeds));
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) {
    std::fprintf(stderr, "%s: --out %s: %s\n", me, o.out.c_str(), ec.message().c_str());
    return 2;
  }
  install_stop_handlers();
  eval::EvalOptions eo;
  eo.duration_s = o.duration_s;
  // The work: calibrations (member x situation), then the cases, then the
  // yield-on repeats; each a job for the threads, results by index.
  struct Job {
    int member, sit;
    eval::EvalCase c;
    bool yield;
    int off_index;  // the yield-off case a yield-on one repeats
  };
  std::vector<Job> jobs;
  for (size_t m = 0; m < members.size(); ++m) {
    for (size_t s = 0; s < sits.size(); ++s) {
      for (sim::DisturbanceMode d : modes) {
        for (uint64_t k = 0; k < o.seeds; ++k) {
          if (o.rotate_situations && k % sits.size() != s) continue;
          eval::EvalCase c{members[m]->name, &members[m]->bench, sits[s], d, o.first_seed + k};
          jobs.push_back({static_cast<int>(m), static_cast<int>(s), c, false, -1});
        }
      }
    }
  }
  const size_t off_jobs = jobs.size();
  for (size_t i = 0; i < off_jobs; ++i) {
    if (jobs[i].c.seed < o.first_seed + o.yield_seeds) {
      Job j = jobs[i];
      j.yield = true;
      j.off_index = static_cast<int>(i);
      jobs.push_back(j);
    }
  }
  const size_t ncal = members.size() * sits.size();
  std::vector<std::vector<double>> thresholds(ncal);
  std::vector<eval::CaseResult> results(jobs.size());
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex print;
  const bool tty = isatty(fileno(stderr)) && !o.quiet;
  const size_t total = ncal + jobs.size();
  auto show = [&](const std::string& label) {
    const size_t d = ++done;
    if (!tty) return;
    std::lock_guard<std::mutex> lock(print);
    std::fprintf(stderr, "\r  [%zu/%zu] %-60s", d, total, label.c_str());
  };
  auto worker = [&](int phase) {
    for (;;) {
      if (failed.load() || stop_flag().load()) return;
      const size_t i = next++;
      if (phase == 0) {
        if (i >= ncal) return;
        const Member& m = *members[i / sits.size()];
        std::string err;
        thresholds[i] = eval::baseline_thresholds(m.bench, sits[i % sits.size()], eo, &err);
        if (thresholds[i].empty()) {
          std::lock_guard<std::mutex> lock(print);
          std::fprintf(stderr, "\n%s: %s calibration: %s\n", me, m.name.c_str(), err.c_str());
          failed = true;
        }
        show(m.name + " " + sits[i % sits.size()] + " baseline threshold");
        continue;
      }
      const size_t lo = phase == 1 ? 0 : off_jobs, hi = phase == 1 ? off_jobs : jobs.size();
      if (lo + i >= hi) return;
      const Job& j = jobs[lo + i];
      eval::EvalOptions jo = eo;
      jo.yield = j.yield;
      const std::vector<double>* bound =
          j.yield ? &results[static_cast<size_t>(j.off_index)].quiet_max_e_rad : nullptr;
      results[lo + i] = eval::run_case(
          j.c, thresholds[static_cast<size_t>(j.member) * sits.size() + j.sit], jo, bound);
      if (!results[lo + i].ok) {
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "\n%s: %s %s: %s\n", me, j.c.member.c_str(), j.c.situation.c_str(),
                     results[lo + i].error.c_str());
        failed = true;
      }
      show(j.c.member + " " + j.c.situation + " mode " +
           (j.c.mode == sim::DisturbanceMode::kA ? "A" : "B") + " seed " +
           std::to_string(j.c.seed) + (j.yield ? " yield on" : ""));
    }
  };
  for (int phase = 0; phase < 3; ++phase) {
    next = 0;
    std::vector<std::thread> pool;
    for (int t = 0; t < o.jobs; ++t) pool.emplace_back(worker, phase);
    for (std::thread& t : pool) t.join();
    if (stop_flag().load()) {
      std::fprintf(stderr, "\n%s: stopped by %s\n", me, stop_signal_name());
      return stop_exit_status();
    }
    if (failed.load()) return 1;
  }
  if (tty) std::fprintf(stderr, "\r%80s\r", "");
  eval::EvalSummary summary;
  summary.command = o.command;
  summary.with_yield = o.yield_seeds > 0;
  for (size_t i = 0; i < off_jobs; ++i) summary.add(results[i]);
  for (size_t i = off_jobs; i < jobs.size(); ++i) {
    const eval::CaseResult& off = results[static_cast<size_t>(jobs[i].off_index)];
    summary.beating_off.insert(summary.beating_off.end(), off.beating.begin(), off.beating.end());
    summary.beating_on.insert(summary.beating_on.end(), results[i].beating.begin(),
                              results[i].beating.end());
  }
  if (!eval::write_report(summary, o.out, o.picture, &error)) {
    std::fprintf(stderr, "%s: %s\n", me, error.c_str());
    return 1;
  }
  std::fputs(eval::summary_markdown(summary).c_str(), stdout);
  std::printf("\nwrote %s/interaction.md, .csv, .gp%s\n", o.out.c_str(), o.picture ? ", .png" : "");
  std::string lines;
  const bool met = eval::targets_met(summary, &lines);
  return o.check && !met ? 1 : 0;
}

}  // namespace mrm::lab
