// SPDX-License-Identifier: Apache-2.0
// mrm-sim: the simulated joint modules (sensor board + amplifier, the QPIDe
// board and linear power amplifier of the paper's bench) as a process on a
// CAN bus. Each cycle it sends SYNC and every joint's SENSOR frame, takes the
// COMMAND frames, and advances the plant: in lock-step only when every joint's
// valid command for the cycle has arrived (or lockstep_timeout_s passes: a
// miss), in real time on the wall clock. Writes the same CSV and metrics.json
// as mrm-lab. --modules-only: no master role at all; the SYNC comes from
// mrm-master and the NMT is its business (modules_only.h).
// Exit: 0 done, 1 an output not written, 2 bad input, 3 CAN, 4 a joint or the
// master never came (no metrics.json then), 128 + signal when stopped by one
// (SIGHUP, SIGINT, SIGTERM).
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "arm_config/arm_loader.h"
#include "arm_config/config_search.h"
#include "arm_ports/arm_ports.h"
#include "bench_config/bench_loader.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "cli/paths.h"
#include "cli/ranges.h"
#include "cli/resources.h"
#include "firmware/protocol/codec.h"
#include "firmware/util/counter_line.h"
#include "hal/monotonic_clock.h"
#include "hal/socketcan_port.h"
#include "hal/stop_signals.h"
#include "sim_bus/bench_auth.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/metrics.h"
#include "sim_bus/metrics_report.h"
#include "sim_bus/modules_only.h"
#include "sim_bus/sim_bus_counters.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace {
std::atomic<bool>& g_stop = mrm::stop_flag();

// How long one receive may block while waiting for the joints: a stop signal
// is seen within this (the receive itself retries EINTR).
constexpr int64_t kWaitSliceNs = 100'000'000;

// Frames taken from the queue once a cycle's window has closed, at most: a
// cycle's own answers are n COMMAND frames; the bound keeps a flood from
// holding the next SYNC back.
constexpr int kLateDrainMax = 64;

bool send_all(mrm::CanPort* port, const mrm::CanFrame& f) {
  // A full queue on vcan is transient: retry briefly, never forever.
  for (int i = 0; i < 1000; ++i) {
    const mrm::CanTxResult r = port->hrt_send(f);
    if (r == mrm::CanTxResult::kOk) return true;
    if (r == mrm::CanTxResult::kError) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return false;
}
}  // namespace

// The checks that need more than one flag, or the bench: "" when the run can
// do what it was asked (an injection that cannot happen is refused, not run).
std::string injection_problem(const CLI::App& app, int inject_joint, uint32_t inject_from,
                              uint64_t cycles, int joints) {
  const bool joint = app.count("--inject-joint") > 0;
  const bool window =
      app.count("--inject-from") + app.count("--inject-cycles") + app.count("--inject-kind") > 0;
  if (!joint && window) return "--inject-from/--inject-cycles/--inject-kind need --inject-joint";
  if (!joint) return "";
  if (app.count("--inject-cycles") == 0) return "--inject-joint needs --inject-cycles";
  if (inject_joint > joints) {
    return "--inject-joint " + std::to_string(inject_joint) + ": the bench has " +
           std::to_string(joints) + " joints";
  }
  if (inject_from >= cycles) {
    return "--inject-from " + std::to_string(inject_from) + ": the run has only " +
           std::to_string(cycles) + " cycles";
  }
  return "";
}

int main(int argc, char** argv) {
  CLI::App app{"mrm-sim: the simulated joint modules of the bench on a CAN bus."};
  std::string iface = "vcan0", config = mrm::config::default_bench_config(),
              situation = "delighting", controller = "adrc", out_dir = "results", csv_name,
              stats_path;
  bool lockstep = true, realtime = false, quiet = false, modules_only = false;
  double duration = -1.0, wait_joints_s = 10.0, wait_master_s = 30.0, wait_first_sync_s = -1.0;
  uint64_t seed = 0;
  int inject_joint = 0;
  uint32_t inject_from = 0, inject_cycles = 0;
  using mrm::cli::add_number;
  using mrm::cli::kWaitSeconds;
  std::string inject_kind = "crc";
  app.add_option("--can", iface, "CAN interface, or one per bus of the bench: vcan0,vcan1")
      ->capture_default_str();
  app.add_option("--config", config, "bench file (YAML)")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  app.add_option("--situation", situation, "situation to run")->capture_default_str();
  app.add_option("--controller", controller, "label of the joints' controller (for the output)")
      ->capture_default_str();
  auto* ls = app.add_flag("--lockstep", lockstep, "advance when every joint answered (default)");
  auto* rt = app.add_flag("--realtime", realtime, "follow the wall clock at the control period")
                 ->excludes(ls);
  app.add_flag("--modules-only", modules_only,
               "play only the modules (sensor boards, amplifiers): SYNC and NMT come from "
               "mrm-master")
      ->excludes(ls)
      ->excludes(rt);
  add_number(&app, "--wait-master", &wait_master_s, kWaitSeconds,
             "--modules-only: end (exit 4) after this long without a SYNC; SIGUSR1 (mrm-lab's, "
             "once mrm-master has exited 0) ends the run at once with what came")
      ->capture_default_str();
  add_number(&app, "--wait-first-sync", &wait_first_sync_s, kWaitSeconds,
             "--modules-only: end (exit 4) when the first SYNC has not come this long "
             "after the modules are ready (default: --wait-master's; mrm-lab, which starts "
             "the joints and the master afterwards, gives its own start-up budget)");
  add_number(&app, "--duration", &duration, mrm::cli::kRunSeconds,
             "simulated seconds (default: the situation's)");
  app.add_option("--seed", seed, "seed (default: the situation's)");
  app.add_option("--out", out_dir, "output folder")
      ->capture_default_str()
      ->check(mrm::cli::output_folder());
  app.add_option("--csv-name", csv_name,
                 "time-series file name in --out (default <situation>_<controller>.csv)")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.empty() || v.find('/') != std::string::npos ? "'" + v + "' is not a file name"
                   : v == "metrics.json" ? "'" + v + "' is the metrics' own file"
                                         : std::string();
          },
          "NAME"));
  app.add_option("--stats", stats_path, "write the amplifier/bus counters as JSON here")
      ->check(mrm::cli::output_file());
  add_number(&app, "--wait-joints", &wait_joints_s, kWaitSeconds,
             "seconds to wait for every joint's heartbeat")
      ->capture_default_str();
  add_number(&app, "--inject-joint", &inject_joint, mrm::cli::kNodeId,
             "fault injection: corrupt this joint's sensor frames (needs --inject-cycles)");
  add_number(&app, "--inject-from", &inject_from, {0, 4294967295.0, "cycles"},
             "fault injection: first cycle (inside the run)");
  add_number(&app, "--inject-cycles", &inject_cycles, {1, 4294967295.0, "cycles"},
             "fault injection: number of cycles");
  mrm::cli::add_choice(&app, "--inject-kind", &inject_kind,
                       {"crc", "stale", "drop", "frozen", "payload", "command-payload"},
                       "fault injection: crc | stale | drop | frozen (the last reading again, "
                       "valid counter and CRC) | payload (position off by 0.05 rad, valid CRC) | "
                       "command-payload (the joint's COMMAND as the amplifier takes it: torque "
                       "bit 14 flipped, valid CRC)");
  app.add_flag("--quiet", quiet, "no progress display");
  app.footer(
      "Exit status: 0 done, 1 an output not written, 2 bad input, 3 CAN, 4 a joint or the master "
      "never came (no metrics.json then), 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it.");
  MRM_CLI_PARSE(app, argc, argv);
  if (wait_first_sync_s <= 0) wait_first_sync_s = wait_master_s;

  mrm::sim::BenchConfig bench;
  std::string load_error;
  const mrm::sim::Situation* situation_cfg = mrm::config::report_missing(
      "mrm-sim", mrm::config::load_bench_situation(config, situation, &bench, &load_error),
      load_error);
  if (!situation_cfg) return 2;
  std::string error;
  const mrm::sim::Situation& sit = *situation_cfg;
  seed = seed ? seed : sit.seed;
  const double run_s = duration > 0 ? duration : sit.duration_s;
  const std::string csv_path =
      out_dir + "/" + (csv_name.empty() ? situation + "_" + controller + ".csv" : csv_name);
  {
    const uint64_t run_cycles = static_cast<uint64_t>(std::llround(run_s / bench.period_s));
    const std::string p = injection_problem(app, inject_joint, inject_from, run_cycles, bench.n());
    if (!p.empty()) {
      std::fprintf(stderr, "mrm-sim: %s\n", p.c_str());
      return 2;
    }
    if (!mrm::cli::run_fits_in_memory(
            "mrm-sim", run_s,
            static_cast<double>(mrm::sim::MetricsAccumulator::bytes_kept(run_cycles, bench.n()))))
      return 2;
    if (run_cycles == 0) {
      std::fprintf(stderr, "mrm-sim: --duration %g s: shorter than one control period (%g s)\n",
                   run_s, bench.period_s);
      return 2;
    }
    const std::string out_problem = mrm::cli::output_file_problem(csv_path);
    if (!out_problem.empty()) {
      std::fprintf(stderr, "mrm-sim: --out/--csv-name: '%s' %s\n", csv_path.c_str(),
                   out_problem.c_str());
      return 2;
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "mrm-sim: --out %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  mrm::SocketCanOptions opts;
  // Room for bursts (a replayed trace, a stalled scheduler) instead of silent
  // kernel drops; drops that still happen are counted (SO_RXQ_OVFL).
  opts.rcvbuf_bytes = 4 << 20;
  // The bench's bus(es): --can vcan0,vcan1 names one interface per bus
  // (bus.buses); the format (classic / FD) is the bench's.
  mrm::config::ArmPorts arm;
  if (!mrm::config::open_arm_ports(bench, iface, opts, &arm, &error)) {
    std::fprintf(stderr, "mrm-sim: %s\n", error.c_str());
    return 3;
  }
  mrm::CanPort* const port = arm.port;
  mrm::install_stop_handlers();
  mrm::install_peer_ended_handler();  // SIGUSR1 from mrm-lab: the master has ended
  const auto wall0 = std::chrono::steady_clock::now();
  mrm::sim::SimulatedModules plant(bench, sit, seed);
  const int n = plant.joints();
  mrm::sim::SimEndpoint endpoint(n, bench.amplifier_watchdog_cycles, bench.bus.format);
  if (bench.bus.authenticate && !mrm::sim::enable_bench_auth(bench, &endpoint, &error)) {
    std::fprintf(stderr, "mrm-sim: %s\n", error.c_str());
    return 2;
  }
  if (inject_joint > 0) {
    mrm::sim::SensorFaultInjection inj;
    inj.joint = inject_joint;
    inj.from_cycle = inject_from;
    inj.cycles = inject_cycles;
    inj.kind = inject_kind == "crc"               ? mrm::sim::SensorFaultInjection::kBadCrc
               : inject_kind == "stale"           ? mrm::sim::SensorFaultInjection::kStaleCounter
               : inject_kind == "frozen"          ? mrm::sim::SensorFaultInjection::kFrozen
               : inject_kind == "payload"         ? mrm::sim::SensorFaultInjection::kPayload
               : inject_kind == "command-payload" ? mrm::sim::SensorFaultInjection::kCommandPayload
                                                  : mrm::sim::SensorFaultInjection::kDrop;
    endpoint.set_fault_injection(inj);
  }
  for (int i = 0; i < n; ++i) endpoint.set_torque_limit(i, plant.torque_limit_nm(i));
  mrm::MonotonicClock clock;

  // Wait for every joint module to report (boot-up / pre-operational heartbeat).
  // With --modules-only that is the master's job: the modules wait for SYNC.
  if (modules_only) {
    std::fprintf(stderr, "mrm-sim: modules ready on %s (%d joints), waiting for SYNC\n",
                 iface.c_str(), n);
  } else {
    bool seen[mrm::sim::kMaxJoints] = {};
    int count = 0;
    const int64_t until = clock.hrt_now_ns() + static_cast<int64_t>(wait_joints_s * 1e9);
    while (count < n && !g_stop.load()) {
      const int64_t left = until - clock.hrt_now_ns();
      if (left <= 0) break;
      mrm::RxFrame rx;
      if (port->hrt_receive(&rx, std::min(left, kWaitSliceNs)) != mrm::CanRxResult::kFrame)
        continue;
      const mrm::FrameKind k = mrm::classify(rx.frame.id);
      if (k.type == mrm::MessageType::kHeartbeat && k.node >= 1 && k.node <= n &&
          !seen[k.node - 1]) {
        seen[k.node - 1] = true;
        ++count;
      }
    }
    if (count < n && !g_stop.load()) {
      for (int i = 0; i < n; ++i) {
        if (!seen[i])
          std::fprintf(stderr, "mrm-sim: joint %d did not send a heartbeat within %.1f s on %s\n",
                       i + 1, wait_joints_s, iface.c_str());
      }
      return 4;
    }
  }

  mrm::sim::CsvWriter csv;
  if (!csv.open(csv_path, n, &error)) {
    std::fprintf(stderr, "mrm-sim: %s\n", error.c_str());
    return 2;
  }
  mrm::sim::MetricsAccumulator metrics(n, plant.period_s(), plant.disturbance().windows());
  const uint64_t cycles = static_cast<uint64_t>(std::llround(run_s / plant.period_s()));
  metrics.reserve(cycles);  // the cycle loop allocates nothing
  const int64_t period_ns = static_cast<int64_t>(plant.period_s() * 1e9);
  const int64_t lockstep_timeout_ns = static_cast<int64_t>(bench.lockstep_timeout_s * 1e9);
  double tau[mrm::sim::kMaxJoints] = {};
  mrm::sim::CycleRecord rec;
  int64_t next_deadline = clock.hrt_now_ns();
  mrm::sim::SimBusCounters bus;  // what this process counts of its bus
  uint64_t k = 0;
  bool master_silent = false;
  uint64_t syncs_taken = 0;
  if (modules_only) {
    const mrm::sim::ModulesRun m = mrm::sim::run_modules_only(
        port, &clock, &plant, &endpoint, &metrics, &csv, cycles,
        {static_cast<int64_t>(wait_first_sync_s * 1e9), static_cast<int64_t>(wait_master_s * 1e9),
         &mrm::peer_ended_flag()},
        &g_stop, !quiet);
    k = m.cycles;
    syncs_taken = m.syncs;
    bus.tx_fail = m.tx_fail;
    master_silent = m.master_silent;
    if (m.master_ended) {
      // Said, not an error: the counters (missed, lost_syncs) carry the loss.
      std::fprintf(stderr,
                   "mrm-sim: the master ended after its last SYNC; the newest SYNC taken was %u "
                   "(%llu never taken, run without commands; %llu open cycle closed without a "
                   "command): lost on the bus\n",
                   m.last_counter, static_cast<unsigned long long>(m.lost_at_end),
                   static_cast<unsigned long long>(m.closed_at_end));
    }
    bus.repeated_syncs = m.repeated_syncs;
    bus.lost_syncs = m.lost_syncs;
    // A cycle the next SYNC closed lacked a command: the endpoint counted it as missed.
  }
  for (; !modules_only && k < cycles && !g_stop.load(); ++k) {
    const uint32_t cycle = static_cast<uint32_t>(k);
    if (!send_all(port, endpoint.hrt_sync_frame(cycle))) ++bus.tx_fail;
    for (int i = 0; i < n; ++i) {
      const mrm::sim::SensorReading& s = plant.reading(i);
      mrm::CanFrame f;
      if (endpoint.hrt_sensor_frame(i, cycle, s.encoder_rad, s.tau_sensor_nm, &f) &&
          !send_all(port, f))
        ++bus.tx_fail;
    }
    next_deadline += period_ns;
    const int64_t wait_until = realtime ? next_deadline : clock.hrt_now_ns() + lockstep_timeout_ns;
    for (;;) {
      if (!realtime && endpoint.hrt_all_commands()) break;
      const int64_t left = wait_until - clock.hrt_now_ns();
      mrm::RxFrame rx;
      if (left <= 0) {
        // Late: take what is already queued, without waiting, then close the
        // cycle. At most kLateDrainMax frames: "until the queue is empty" never
        // ended under a flood the host was too slow for (real-time joints'
        // local-tick COMMANDs inside a loaded UML: SYNC silent for 10.9 s).
        // What is left waits for the next cycle's window.
        for (int i = 0; i < kLateDrainMax && port->hrt_receive(&rx, 0) == mrm::CanRxResult::kFrame;
             ++i)
          endpoint.hrt_on_frame(rx.frame);
        if (!realtime && !endpoint.hrt_all_commands()) ++bus.lockstep_timeouts;
        break;
      }
      if (port->hrt_receive(&rx, left) == mrm::CanRxResult::kFrame) endpoint.hrt_on_frame(rx.frame);
    }
    // Real time: a cycle that overran its period skips ahead instead of bursting.
    if (realtime && clock.hrt_now_ns() > next_deadline + period_ns) {
      const int64_t behind = (clock.hrt_now_ns() - next_deadline) / period_ns;
      next_deadline += behind * period_ns;
      bus.realtime_overruns += static_cast<uint64_t>(behind);
    }
    if (k == 0) {
      mrm::CanFrame f;
      mrm::encode_nmt(mrm::NmtMsg{mrm::NmtCommand::kStart, 0}, &f, bench.bus.format);
      if (endpoint.authenticating()) endpoint.hrt_sign_nmt(&f);
      if (!send_all(port, f)) ++bus.tx_fail;
    }
    endpoint.hrt_close_cycle(tau);
    plant.hrt_apply(tau, nullptr, &rec);
    metrics.hrt_add(rec);
    csv.hrt_write(rec);
    if (!quiet && (k % 5000) == 0) {
      std::fprintf(stderr, "\r  mrm-sim %-12s %6.1f / %.0f s", situation.c_str(), rec.t, run_s);
    }
  }
  if (!quiet && !modules_only) std::fprintf(stderr, "\r%60s\r", "");
  // Turn the joints' amplifiers off on the way out: stop every node (with
  // --modules-only the master does that).
  if (!modules_only) {
    mrm::CanFrame f;
    mrm::encode_nmt(mrm::NmtMsg{mrm::NmtCommand::kEnterPreOperational, 0}, &f, bench.bus.format);
    if (endpoint.authenticating()) endpoint.hrt_sign_nmt(&f);
    send_all(port, f);
  }
  // A run in which no cycle ran (stopped first, no master) writes neither the
  // CSV nor metrics.json: all-zero errors would read as a perfect run and
  // replace the last real one.
  const bool ran = k > 0;
  if (ran && !csv.close(&error)) {
    std::fprintf(stderr, "mrm-sim: %s\n", error.c_str());
    return 1;
  }
  if (metrics.dropped() > 0) {  // the loop keeps records within the room reserved for the run
    std::fprintf(stderr, "mrm-sim: %llu records past the metrics' reserved room were not kept\n",
                 static_cast<unsigned long long>(metrics.dropped()));
    return 1;
  }
  mrm::sim::RunResult r;
  r.situation = situation;
  r.controller = controller;
  r.joints = metrics.finish();
  r.cycles = k;
  r.seed = seed;
  r.simulated_s = static_cast<double>(k) * plant.period_s();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.realtime_factor = r.wall_s > 0 ? r.simulated_s / r.wall_s : 0;
  r.endpoint = endpoint.counters();
  mrm::lab::RunContext ctx;
  ctx.bus = iface.empty() ? arm.interfaces[0] : iface;
  ctx.bench = &bench;
  if (ran && !mrm::lab::write_metrics_json(out_dir + "/metrics.json", {r}, ctx, &error)) {
    std::fprintf(stderr, "mrm-sim: %s\n", error.c_str());
    return 1;
  }
  const mrm::CanCounters pc = port->counters();
  bus.rx_overflow = pc.rx_overflow;
  bus.bus_off = pc.bus_off;
  bus.sync_mismatches = arm.multi ? arm.multi->broadcast_mismatches() : 0;
  bus.sync_overflows = arm.multi ? arm.multi->broadcast_overflows() : 0;
  mrm::CounterLine line;
  mrm::sim::for_each_sim_counter(
      endpoint.counters(), bus, [&line](const mrm::CounterInfo& c, uint64_t v) { line.add(c, v); });
  std::fprintf(stderr, "mrm-sim: %llu cycles in %.1f s wall;%s\n", (unsigned long long)k, r.wall_s,
               line.c_str());
  int rc = 0;
  if (!stats_path.empty()) {
    nlohmann::json j = {{"cycles", k}, {"wall_s", r.wall_s}};
    mrm::sim::for_each_sim_counter(endpoint.counters(), bus,
                                   [&j](const mrm::CounterInfo& c, uint64_t v) { j[c.name] = v; });
    if (!mrm::lab::write_file_atomic(stats_path, j.dump(2) + "\n", &error)) {
      std::fprintf(stderr, "mrm-sim: --stats: %s\n", error.c_str());
      rc = 1;
    }
  }
  if (master_silent && syncs_taken == 0) {
    std::fprintf(stderr, "mrm-sim: no first SYNC %.1f s after the modules were ready: no master\n",
                 wait_first_sync_s);
    return 4;
  }
  if (master_silent) {
    std::fprintf(stderr, "mrm-sim: no SYNC for %.1f s after %llu cycles: the master is gone\n",
                 wait_master_s, (unsigned long long)k);
    return 4;
  }
  if (g_stop.load()) {
    std::fprintf(stderr, "mrm-sim: stopped by %s after %llu cycles%s\n", mrm::stop_signal_name(),
                 (unsigned long long)k, ran ? "" : "; no CSV, no metrics.json");
    return mrm::stop_exit_status();
  }
  if (!ran) {
    std::fprintf(stderr, "mrm-sim: no cycle ran; no CSV, no metrics.json\n");
    return 1;
  }
  return rc;
}
