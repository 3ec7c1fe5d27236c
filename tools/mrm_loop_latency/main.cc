// SPDX-License-Identifier: Apache-2.0
// mrm-loop-latency (wrapper: tools/loop-latency): the wake-up latency of
// mrm-joint's real-time loop next to cyclictest's on this machine's kernel,
// in the same run, one after the other (alternating --rounds times, each
// S / rounds seconds), same period, priority and CPU.
//
//   tools/loop-latency [--seconds 30] [--rounds 10] [--priority 80] [--cpu N] [--no-traffic]
//
// Why 10 rounds of 3 s: this shared host's latency comes in bursts of seconds
// (cyclictest's own p99 went from 75 to 6858 us between runs minutes apart).
// With 2 rounds of 5 s one burst can fall in one side's share: four runs on an
// idle host gave p99 ratios 0.69-2.05. Finer rounds share the bursts more
// evenly but do not remove them: six runs at 10 x 3 s gave 0.14-1.38, median
// 0.90 (2026-12-20). Judge the median of several runs.
//
// 1. cyclictest -m -q --default-system -t 1 -p P -a C -i PERIOD -D S -h 1000
//    (rt-tests; --default-system: it leaves /dev/cpu_dma_latency alone, as the
//    loop does, so both see the same power management):
//    the floor the kernel sets; percentiles from its histogram.
// 2. The loop: runtime/realtime_loop.h with a JointModule (joint 1 of
//    the 2-joint bench, ADRC) on a lock-free in-process link; a thread on
//    another CPU (when there is one) plays the simulator: SYNC + SENSOR every
//    period, NMT start, takes the commands. Same rt setup as mrm-joint
//    --rt-priority P --cpu C --mlockall.
// Prints p50 / p99 / max of both and, last, the ratio at p99 (target <= 1.2).
// --master: the loop is mrm-master's real-time SYNC loop instead, with the
// bench's joints played on the link (master_round.h).
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "arm_config/config_search.h"
#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "cli/ranges.h"
#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "runtime/realtime_loop.h"
#include "runtime/spsc_can_link.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/sim_endpoint.h"
#include "tools/mrm_loop_latency/cyclictest_histogram.h"
#include "tools/mrm_loop_latency/master_round.h"

namespace {

using mrm::runtime::LatencyHistogram;

struct Summary {
  uint32_t p50 = 0, p99 = 0;
  double max_us = 0, mean_us = 0;
  uint64_t n = 0, overflow = 0;
};

void merge(LatencyHistogram* into, const LatencyHistogram& h) {
  for (uint32_t b = 0; b < LatencyHistogram::kBuckets; ++b) into->buckets[b] += h.buckets[b];
  into->overflow += h.overflow;
  into->count += h.count;
  into->sum_ns += h.sum_ns;
  if (h.min_ns < into->min_ns) into->min_ns = h.min_ns;
  if (h.max_ns > into->max_ns) into->max_ns = h.max_ns;
}

Summary summarize(const LatencyHistogram& h) {
  return {h.hrt_percentile_us(0.5),
          h.hrt_percentile_us(0.99),
          h.max_ns / 1e3,
          h.mean_us(),
          h.count,
          h.overflow};
}

bool run_cyclictest(const std::string& exe, int seconds, int priority, int cpu, int period_us,
                    LatencyHistogram* out, std::string* cmdline, std::string* error) {
  char cmd[512];
  std::snprintf(cmd, sizeof cmd,
                "%s -m -q --default-system -t 1 -p %d -a %d -i %d -D %d -h %u 2>&1", exe.c_str(),
                priority, cpu, period_us, seconds, LatencyHistogram::kBuckets);
  *cmdline = cmd;
  FILE* p = popen(cmd, "r");
  if (!p) {
    *error = "cannot run " + exe;
    return false;
  }
  std::string text;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  const int rc = pclose(p);
  if (rc != 0 || text.find("Usage:") != std::string::npos) {
    *error = "cyclictest failed (status " + std::to_string(rc) + "): " + text.substr(0, 400) +
             "\n(Debian/Ubuntu: apt-get install rt-tests; it needs root or rtprio for -p, and "
             "memlock for -m)";
    return false;
  }
  return mrm::latency::parse_cyclictest_histogram(text, out, error);
}

// The simulator's side: SYNC + SENSOR each period on its own clock, commands back.
void play_simulator(mrm::CanPort* port, mrm::Clock* clock, int64_t period_ns,
                    const std::atomic<bool>* stop, uint64_t* commands_ok) {
  mrm::sim::SimEndpoint ep(1, 5);
  double tau[1] = {};
  int64_t next = clock->hrt_now_ns();
  for (uint32_t k = 0; !stop->load(std::memory_order_relaxed); ++k) {
    port->hrt_send(ep.hrt_sync_frame(k));
    mrm::CanFrame f;
    if (ep.hrt_sensor_frame(0, k, 0.05 * std::sin(k * 1e-3), 0.0, &f)) port->hrt_send(f);
    if (k == 5) {
      mrm::encode_nmt(mrm::NmtMsg{mrm::NmtCommand::kStart, 1}, &f);
      port->hrt_send(f);
    }
    next += period_ns;
    clock->hrt_sleep_until(next);
    mrm::RxFrame rx;
    while (port->hrt_receive(&rx, 0) == mrm::CanRxResult::kFrame) ep.hrt_on_frame(rx.frame);
    ep.hrt_close_cycle(tau);
  }
  *commands_ok = ep.counters().commands_ok;
}

void print_row(const char* name, const Summary& s) {
  std::printf("  %-30s %10llu %8u %8u %10.1f %9.1f %9llu\n", name, (unsigned long long)s.n, s.p50,
              s.p99, s.max_us, s.mean_us, (unsigned long long)s.overflow);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Wake-up latency of mrm-joint's real-time loop next to cyclictest's."};
  int seconds = 30, priority = 80, cpu = -1, period_us = 1000;
  int rounds = 10;
  bool no_traffic = false, master = false, arm_started = true;
  std::string cyclictest = "cyclictest", config = mrm::config::default_bench_config();
  using mrm::cli::add_number;
  add_number(&app, "--seconds", &seconds, {1, 86400, "s"},
             "length of each of the two runs (in whole seconds a round: seconds / rounds, "
             "rounded down)")
      ->capture_default_str();
  add_number(&app, "--priority", &priority, mrm::cli::kRtPriority, "SCHED_FIFO priority of both")
      ->capture_default_str();
  add_number(&app, "--cpu", &cpu, mrm::cli::kCpu, "CPU both run on (default: the last one)");
  add_number(&app, "--period-us", &period_us, {100, 100000, "us"}, "period of both")
      ->capture_default_str();
  add_number(&app, "--rounds", &rounds, {1, 100, "rounds"},
             "alternate cyclictest and the loop this many times "
             "(seconds / rounds each), so a drifting host load hits both")
      ->capture_default_str();
  app.add_flag("--no-traffic", no_traffic, "the loop runs without a simulator thread");
  app.add_flag("--master", master,
               "measure mrm-master's real-time SYNC loop (the bench's joints played on the link)");
  app.add_option("--cyclictest", cyclictest, "cyclictest executable")->capture_default_str();
  app.add_option("--config", config, "bench file (the joint's parameters)")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  MRM_CLI_PARSE(app, argc, argv);
  const int ncpu = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  if (cpu < 0) cpu = ncpu - 1;
  const int sim_cpu = ncpu > 1 ? (cpu == 0 ? 1 : 0) : -1;

  mrm::sim::BenchConfig bench;
  std::string error;
  if (!mrm::config::load_bench(config, &bench, &error)) {
    std::fprintf(stderr, "loop-latency: %s\n", error.c_str());
    return 2;
  }
  mrm::module::JointModuleConfig cfg = mrm::sim::joint_module_config(
      bench, bench.situations.begin()->second, 0, mrm::control::ControllerKind::kAdrc);
  // Timing, not supervision, is measured: a late simulator thread on a busy
  // host must not fault the joint (a faulted joint skips the control law).
  cfg.safety.sensor_fault_cycles = 1000;

  const int round_s = std::max(1, seconds / rounds);  // what runs: whole seconds a round
  std::printf(
      "loop-latency: %d s each, period %d us, SCHED_FIFO %d, CPU %d of %d; %s\n", round_s * rounds,
      period_us, priority, cpu, ncpu,
      no_traffic ? "no traffic" : ("simulator thread on CPU " + std::to_string(sim_cpu)).c_str());
  std::fflush(stdout);

  LatencyHistogram ct_all, loop_all;
  mrm::runtime::LoopStats st;  // the last round's loop statistics
  std::string ct_cmd, rt_message;
  uint64_t commands_ok = 0, module_cycles = 0;
  mrm::FaultCode fault = mrm::FaultCode::kNone;
  for (int round = 0; round < rounds; ++round) {
    // 1. cyclictest.
    LatencyHistogram ct;
    if (!run_cyclictest(cyclictest, round_s, priority, cpu, period_us, &ct, &ct_cmd, &error)) {
      std::fprintf(stderr, "loop-latency: %s\n", error.c_str());
      return 3;
    }
    merge(&ct_all, ct);
    if (master) {
      const mrm::latency::MasterRound m =
          mrm::latency::run_master_round(round_s, period_us, priority, cpu, sim_cpu, bench.plant.n);
      if (!m.rt_message.empty()) rt_message = m.rt_message;
      arm_started = arm_started && m.operational;
      merge(&loop_all, m.loop.wake);
      st = m.loop;
      module_cycles += m.syncs;
      commands_ok += m.commands;
      continue;
    }

    // 2. The loop, on a thread set up like mrm-joint's main thread.
    mrm::MonotonicClock clock;
    auto link = std::make_unique<mrm::runtime::SpscCanLink>(&clock);
    mrm::runtime::RealtimeLoopOptions opt;
    opt.period_ns = static_cast<int64_t>(period_us) * 1000;
    opt.sync_timeout_ns = static_cast<int64_t>(bench.safety.sync_timeout_s * 1e9);
    opt.max_cycles = static_cast<uint64_t>(round_s) * 1'000'000 / static_cast<uint64_t>(period_us);
    auto loop = std::make_unique<mrm::runtime::RealtimeLoop>(link->a(), &clock, opt, nullptr);
    mrm::module::JointModule module(cfg, loop->module_port());
    std::atomic<bool> stop_sim{false}, stop_loop{false};
    uint64_t answered = 0;
    std::thread sim;
    if (!no_traffic) {
      sim = std::thread([&] {
        if (sim_cpu >= 0) mrm::pin_to_cpu(sim_cpu);
        mrm::set_fifo_priority(priority > 1 ? priority - 1 : 1);  // regular traffic
        play_simulator(link->b(), &clock, opt.period_ns, &stop_sim, &answered);
      });
    }
    std::thread rt([&] {
      mrm::RtOptions o;
      o.lock_memory = true;
      o.fifo_priority = priority;
      o.cpu = cpu;
      o.prefault_stack_kib = 64;
      const mrm::RtResult r = mrm::rt_setup(o);
      if (!r.ok) rt_message = r.message;
      module.boot();
      loop->hrt_run(&module, &stop_loop);
    });
    rt.join();
    stop_sim = true;
    if (sim.joinable()) sim.join();
    st = loop->stats();
    merge(&loop_all, st.wake);
    commands_ok += answered;
    module_cycles += module.counters().cycles;
    if (module.fault() != mrm::FaultCode::kNone) fault = module.fault();
  }
  if (!rt_message.empty()) {
    std::fprintf(stderr,
                 "loop-latency: real-time setup incomplete (figures are not comparable):\n%s\n",
                 rt_message.c_str());
  }
  const Summary a = summarize(ct_all), b = summarize(loop_all);

  std::printf("\n  %d round(s), each: cyclictest %d s, then the loop %d s\n", rounds, round_s,
              round_s);
  std::printf("  cyclictest: %s\n", ct_cmd.c_str());
  std::printf(
      "  loop: %llu module cycles, commands answered %llu, fault %s; last round: overruns "
      "%llu, missed %llu\n",
      (unsigned long long)module_cycles, (unsigned long long)commands_ok, mrm::to_string(fault),
      (unsigned long long)st.overruns, (unsigned long long)st.missed_cycles);
  if (master) {
    std::printf(
        "  (--master: \"module cycles\" are SYNC frames sent, commands the master saw; "
        "every round's arm started: %s)\n",
        arm_started ? "yes" : "NO");
  }
  if (!master)  // the master's loop is timed as a whole (busy_max_us in its --stats)
    std::printf(
        "  loop stages us, last round (min/mean/max): read %.1f/%.1f/%.1f compute %.1f/%.1f/%.1f "
        "write %.1f/%.1f/%.1f\n\n",
        st.read.min_ns / 1e3, st.read.mean_ns() / 1e3, st.read.max_ns / 1e3,
        st.compute.min_ns / 1e3, st.compute.mean_ns() / 1e3, st.compute.max_ns / 1e3,
        st.write.min_ns / 1e3, st.write.mean_ns() / 1e3, st.write.max_ns / 1e3);
  std::printf(
      "  wake-up latency (us)                samples      p50      p99        max      mean  "
      "overflow\n");
  print_row("cyclictest", a);
  print_row(master ? "mrm-master SYNC loop" : "mrm-joint real-time loop", b);
  const double ratio = a.p99 > 0 ? static_cast<double>(b.p99) / a.p99 : 0.0;
  std::printf("\n  p99 ratio loop / cyclictest: %.2f (target <= 1.2: %s)\n", ratio,
              ratio <= 1.2 ? "met" : "NOT met");
  return 0;
}
