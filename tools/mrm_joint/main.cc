// SPDX-License-Identifier: Apache-2.0
// mrm-joint: one joint module's controller as a process on a CAN bus.
//   mrm-joint --joint 1 --can vcan0 --situation delighting [--controller adrc]
//   mrm-joint --joint 1 --realtime --rt-priority 80 --cpu 1 --mlockall ...
// It reads only its own joint's frames (decentralized), answers every SYNC
// with a torque command, reports STATUS/heartbeat/EMCY, and on SIGHUP, SIGINT
// or SIGTERM sends its torque-off frame, prints its counters, writes --stats and
// exits 128 + the signal (hal/stop_signals.h). --lockstep (default): the SYNC frame is the
// clock. --realtime: a fixed-rate loop on CLOCK_MONOTONIC (realtime_loop.h);
// SIGUSR1 prints its timing statistics.
// Exit: 0, 1 telemetry or stats not written, 2 bad input, 3 CAN, 5 real-time
// setup failed with --require-rt, 128 + signal when a signal stopped it.
//
// Threads: the control loop runs on the main thread (the one rt_setup()
// prepares); a signal thread (sigwait: SIGHUP/SIGINT/SIGTERM stop, SIGUSR1 report,
// rate-limited overrun warnings) and the telemetry writer are started before
// rt_setup(), so they inherit neither SCHED_FIFO nor the CPU pinning.
#include <pthread.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "arm_config/arm_loader.h"
#include "arm_config/config_search.h"
#include "arm_config/epoch_file.h"
#include "arm_config/key_file.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "cli/ranges.h"
#include "cli/table_options.h"
#include "firmware/module/identification_params.h"
#include "firmware/protocol/wire_format.h"
#include "firmware/util/counter_line.h"
#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "hal/socketcan_port.h"
#include "hal/stop_signals.h"
#include "runtime/lockstep_driver.h"
#include "runtime/realtime_loop.h"
#include "runtime/telemetry.h"

namespace {
std::atomic<bool>& g_stop = mrm::stop_flag();

// SIGHUP/SIGINT/SIGTERM stop the loop, SIGUSR1 prints the loop's statistics (a
// snapshot through the loop's lock-free ring), SIGUSR2 ends this thread.
// Overruns are reported at most once a second (ros2_control style).
void signal_thread(const sigset_t* set, mrm::runtime::RealtimeLoop* loop, int joint) {
  uint64_t reported_overruns = 0;
  char who[32];
  std::snprintf(who, sizeof who, "mrm-joint %d", joint);
  for (;;) {
    const timespec one_second{1, 0};
    const int sig = sigtimedwait(set, nullptr, &one_second);
    if (sig == SIGUSR2) return;
    if (mrm::is_stop_signal(sig)) mrm::note_stop_signal(sig);
    if (sig == SIGUSR1) {
      if (!loop) {
        std::fprintf(stderr, "%s: SIGUSR1: timing statistics exist in --realtime mode only\n", who);
      } else {
        loop->request_snapshot();
        mrm::runtime::LoopStats snap;
        bool got = false;
        for (int i = 0; i < 200 && !(got = loop->take_snapshot(&snap)); ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (got) {
          print_loop_stats(snap, loop->options().period_ns, who, stderr);
        } else {
          std::fprintf(stderr, "%s: SIGUSR1: the loop posted no snapshot within 200 ms\n", who);
        }
      }
    }
    if (loop && loop->overruns() > reported_overruns) {
      reported_overruns = loop->overruns();
      std::fprintf(
          stderr,
          "%s: overrun: %llu cycles ended past their deadline so far, %llu periods skipped\n", who,
          (unsigned long long)reported_overruns, (unsigned long long)loop->missed_cycles());
    }
  }
}

nlohmann::json stage_json(const mrm::runtime::StageStats& s) {
  return {{"min_us", s.n ? s.min_ns / 1e3 : 0.0},
          {"mean_us", s.mean_ns() / 1e3},
          {"max_us", s.max_ns / 1e3}};
}

nlohmann::json timing_json(const mrm::runtime::LoopStats& s, int64_t period_ns) {
  return {{"period_us", period_ns / 1e3},
          {"cycles", s.cycles},
          {"overruns", s.overruns},
          {"missed_cycles", s.missed_cycles},
          {"local_ticks", s.local_ticks},
          {"sync_timeouts", s.sync_timeouts},
          {"frames", s.frames},
          {"rx_errors", s.rx_errors},
          {"tx_failures", s.tx_failures},
          {"wake_us",
           {{"min", s.wake.count ? s.wake.min_ns / 1e3 : 0.0},
            {"p50", s.wake.hrt_percentile_us(0.5)},
            {"p99", s.wake.hrt_percentile_us(0.99)},
            {"max", s.wake.max_ns / 1e3},
            {"mean", s.wake.mean_us()},
            {"overflow", s.wake.overflow}}},
          {"read", stage_json(s.read)},
          {"compute", stage_json(s.compute)},
          {"write", stage_json(s.write)},
          {"busy", stage_json(s.busy)}};
}

// The module's counts with the socket's (frames the kernel dropped for us,
// sends it refused, bus-off events): firmware/module/module_counters.h.
void print_counters(const mrm::module::JointModule& m, const mrm::CanCounters& p, FILE* out) {
  mrm::CounterLine line;
  mrm::module::for_each_joint_counter(
      m.counters(), p, [&line](const mrm::CounterInfo& k, uint64_t v) { line.add(k, v); });
  std::fprintf(out, "mrm-joint %u: state=%s fault=%s%s\n", m.node(),
               mrm::to_string(m.drive_state()), mrm::to_string(m.fault()), line.c_str());
}

bool write_stats(const std::string& path, const mrm::module::JointModule& m,
                 const mrm::CanCounters& p, const mrm::runtime::RealtimeLoop* loop) {
  nlohmann::json j = {{"joint", m.node()},
                      {"drive_state", mrm::to_string(m.drive_state())},
                      {"fault", mrm::to_string(m.fault())},
                      {"mode", loop ? "realtime" : "lockstep"}};
  mrm::module::for_each_joint_counter(
      m.counters(), p, [&j](const mrm::CounterInfo& k, uint64_t v) { j[k.name] = v; });
  if (loop) j["timing"] = timing_json(loop->stats(), loop->options().period_ns);
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  return f.good() && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}
// An authenticated bench: the joint's own keys and the highest master epoch
// it took before (arm_config/key_file.h, epoch_file.h); false after saying
// what is wrong (the key is never printed).
bool joint_auth(int joint, const std::string& config, const std::string& key_file,
                std::string* epoch_file, mrm::module::JointModuleConfig* cfg) {
  if (key_file.empty()) {
    std::fprintf(stderr,
                 "mrm-joint: --key-file is required: the bench %s authenticates its bus "
                 "(bus.authenticate)\n",
                 config.c_str());
    return false;
  }
  mrm::arm::KeyRecord own;
  std::string error;
  if (!mrm::arm::load_key_file(key_file, &own, &error) ||
      !mrm::arm::joint_keys(own, key_file, joint, &cfg->keys, &error)) {
    std::fprintf(stderr, "mrm-joint: --key-file: %s\n", error.c_str());
    return false;
  }
  cfg->keys_valid = true;
  if (epoch_file->empty()) *epoch_file = mrm::arm::epoch_file_for(key_file);
  uint32_t kept = 0;
  switch (mrm::arm::read_epoch(*epoch_file, &kept, &error)) {
    case mrm::arm::EpochRead::kBad:
      std::fprintf(stderr, "mrm-joint: --epoch-file: %s\n", error.c_str());
      return false;
    case mrm::arm::EpochRead::kMissing:
      std::fprintf(stderr, "mrm-joint %d: epoch file %s: missing; taking the master's epoch\n",
                   joint, epoch_file->c_str());
      break;
    case mrm::arm::EpochRead::kOk:
      cfg->min_epoch = kept;
      break;
  }
  return true;
}

// Leaving: the highest epoch taken, kept for the next boot (if it rose).
bool keep_epoch(const std::string& path, uint32_t kept, uint32_t taken) {
  std::string error;
  if (taken <= kept || mrm::arm::write_epoch(path, taken, &error)) return true;
  std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
  return false;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mrm-joint: one joint module's decentralized robust ADRC controller on a CAN bus."};
  int joint = 1;
  std::string iface = "vcan0", config = mrm::config::default_bench_config(),
              situation = "delighting", controller = "adrc", log_path, stats_path, key_file,
              epoch_file;
  bool lockstep = true, realtime = false, auto_start = false;
  int rt_priority = 0, cpu = -1;
  size_t prefault_kib = 0;
  bool mlock = false, require_rt = false;
  mrm::cli::add_number(&app, "--joint", &joint, mrm::cli::kNodeId,
                       "joint number N (1-based); its CAN node id is N")
      ->required();
  app.add_option("--can", iface, "CAN interface (vcan0, can0)")->capture_default_str();
  app.add_option("--config", config, "bench file (YAML)")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  app.add_option("--situation", situation,
                 "situation whose control condition and trajectory this joint runs")
      ->capture_default_str();
  mrm::cli::add_choice(&app, "--controller", &controller, {"adrc", "baseline-sgn", "baseline-sat"},
                       "the joint's control law")
      ->capture_default_str();
  auto* ls = app.add_flag("--lockstep", lockstep, "clock from the simulator's SYNC (default)");
  app.add_flag("--realtime", realtime,
               "fixed-rate loop on CLOCK_MONOTONIC (see tools/loop-latency)")
      ->excludes(ls);
  app.add_flag("--auto-start", auto_start, "go operational without waiting for NMT start");
  // The identification mode's limits (NMT enter_identification; mrm-master
  // identify is told the same ones).
  mrm::module::IdentificationParams identification;
  size_t rows = 0;
  const auto* identification_table = mrm::module::identification_param_table(&rows);
  mrm::cli::add_table_options(&app, identification_table, rows, &identification, "identify-",
                              mrm::module::kIdentificationFlags);
  // The key is read from the file only: never an argument, never printed.
  app.add_option("--key-file", key_file,
                 "authenticated bus: this joint's keys (`0 <master's>` and `N <its own>`, 32 hex "
                 "digits each; owner-only, chmod 600)");
  app.add_option("--epoch-file", epoch_file,
                 "authenticated bus: the highest master epoch this joint took, kept across its "
                 "reboots (default: the key file + .epoch)")
      ->check(mrm::cli::output_file());
  app.add_option("--log", log_path, "write per-cycle telemetry CSV here (through a lock-free ring)")
      ->check(mrm::cli::output_file());
  app.add_option("--stats", stats_path, "write the counters as JSON here on exit")
      ->check(mrm::cli::output_file());
  mrm::cli::add_number(&app, "--rt-priority", &rt_priority, mrm::cli::kRtPriority,
                       "run the loop SCHED_FIFO at this priority");
  mrm::cli::add_number(&app, "--cpu", &cpu, mrm::cli::kCpu, "pin the loop thread to this CPU");
  app.add_flag("--mlockall", mlock, "lock all memory (mlockall MCL_CURRENT|MCL_FUTURE)");
  mrm::cli::add_number(&app, "--prefault-kib", &prefault_kib, mrm::cli::kPrefaultKib,
                       "pre-fault this much of the loop's stack");
  app.add_flag("--require-rt", require_rt, "exit (status 5) if any real-time setup step fails");
  app.footer(
      "Exit status: 0, 1 telemetry or stats not written, 2 bad input, 3 CAN, 5 real-time setup "
      "failed with --require-rt, 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it (after "
      "its torque-off frame and --stats).");
  MRM_CLI_PARSE(app, argc, argv);

  mrm::arm::ArmConfig bench;
  std::string load_error;
  // The master's record (bus.key_file) is the master's: the joint reads its own file.
  const mrm::arm::Situation* situation_cfg = mrm::config::report_missing(
      "mrm-joint", mrm::config::load_arm_situation(config, situation, &bench, &load_error, false),
      load_error);
  if (!situation_cfg) return 2;
  std::string error;
  if (joint > bench.n()) {
    std::fprintf(stderr, "mrm-joint: --joint %d: the bench %s has %d joints\n", joint,
                 config.c_str(), bench.n());
    return 2;
  }
  mrm::control::ControllerKind kind;
  if (!mrm::control::parse_controller_kind(controller.c_str(), &kind)) {
    std::fprintf(stderr,
                 "mrm-joint: --controller %s: expected adrc, baseline-sgn or baseline-sat\n",
                 controller.c_str());
    return 2;
  }
  const mrm::arm::Situation& sit = *situation_cfg;
  mrm::module::JointModuleConfig cfg = mrm::arm::joint_module_config(bench, sit, joint - 1, kind);
  cfg.auto_start = auto_start;
  cfg.identification = identification;
  cfg.identification_turn = static_cast<uint8_t>(joint - 1);
  cfg.identification_turns = static_cast<uint8_t>(bench.n());
  if (!bench.bus.authenticate && !key_file.empty()) {
    std::fprintf(stderr, "mrm-joint: --key-file: the bench %s does not authenticate its bus\n",
                 config.c_str());
    return 2;
  }
  if (bench.bus.authenticate && !joint_auth(joint, config, key_file, &epoch_file, &cfg)) return 2;

  mrm::SocketCanOptions opts;
  // Room for bursts (a replayed trace, a stalled scheduler) instead of silent
  // kernel drops; drops that still happen are counted (SO_RXQ_OVFL).
  opts.rcvbuf_bytes = 4 << 20;
  opts.receive_own_messages = false;  // what comes on our ids is another node's
  opts.fd_frames = bench.bus.format == mrm::wire::BusFormat::kFd;  // the bench's bus (bus.format)
  auto port = mrm::SocketCanPort::open(iface.c_str(), opts, &error);
  if (!port) {
    std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
    return 3;
  }
  // Decentralized: the kernel hands this process only NMT, SYNC and its own
  // joint's SENSOR frames (every other frame would cost a wake-up per cycle),
  // and any frame on its own transmit ids: with receive_own_messages off
  // (the default) those are another node's, a duplicate node id
  // (firmware/module/joint_module.h).
  const uint32_t node = static_cast<uint32_t>(joint);
  const mrm::CanFilter filters[] = {{mrm::wire::kNmtId, 0x7FF, false},
                                    {mrm::wire::kSyncId, 0x7FF, false},
                                    {mrm::sensor_id(static_cast<uint8_t>(joint)), 0x7FF, false},
                                    {mrm::wire::kCommandBase + node, 0x7FF, false},
                                    {mrm::wire::kStatusBase + node, 0x7FF, false},
                                    {mrm::wire::kEmcyBase + node, 0x7FF, false},
                                    {mrm::wire::kHeartbeatBase + node, 0x7FF, false}};
  if (!port->set_filters(filters, sizeof filters / sizeof filters[0])) {
    std::fprintf(stderr, "mrm-joint: cannot set CAN filters on %s\n", iface.c_str());
    return 3;
  }
  // Every thread started from here on inherits this mask; the signal thread
  // takes the signals with sigtimedwait, the loop is never interrupted.
  sigset_t sigs;
  sigemptyset(&sigs);
  mrm::add_stop_signals(&sigs);
  for (int sig : {SIGUSR1, SIGUSR2}) sigaddset(&sigs, sig);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  mrm::runtime::TelemetryLogger telemetry;
  if (!log_path.empty() && !telemetry.start(log_path, &error)) {
    std::fprintf(stderr, "mrm-joint: --log: %s\n", error.c_str());
    return 2;
  }
  mrm::runtime::TelemetryLogger* telemetry_ptr = log_path.empty() ? nullptr : &telemetry;
  mrm::MonotonicClock clock;
  std::unique_ptr<mrm::runtime::RealtimeLoop> loop;
  if (realtime) {
    mrm::runtime::RealtimeLoopOptions ro;
    ro.period_ns = static_cast<int64_t>(std::llround(cfg.control.period_s * 1e9));
    ro.sync_timeout_ns = static_cast<int64_t>(std::llround(bench.safety.sync_timeout_s * 1e9));
    loop = std::make_unique<mrm::runtime::RealtimeLoop>(port.get(), &clock, ro, telemetry_ptr);
  }
  std::thread signals(signal_thread, &sigs, loop.get(), joint);
  auto finish_threads = [&] {
    pthread_kill(signals.native_handle(), SIGUSR2);
    signals.join();
  };

  if (rt_priority > 0 || cpu >= 0 || mlock || prefault_kib > 0) {
    mrm::RtOptions rt;
    rt.lock_memory = mlock;
    rt.fifo_priority = rt_priority;
    rt.cpu = cpu;
    rt.prefault_stack_kib = prefault_kib;
    const mrm::RtResult r = mrm::rt_setup(rt);
    if (!r.ok) {
      // Said once, here; the loop then runs with what it got.
      std::fprintf(stderr, "mrm-joint %d: real-time setup incomplete%s:\n%s", joint,
                   require_rt ? " (--require-rt: exiting)" : ", running on without it",
                   r.message.c_str());
      if (!r.message.empty() && r.message.back() != '\n') std::fputc('\n', stderr);
      if (require_rt) {
        finish_threads();
        if (telemetry_ptr) telemetry.stop(&error);
        return 5;
      }
    }
  } else if (require_rt) {
    std::fprintf(stderr,
                 "mrm-joint: --require-rt without --rt-priority/--cpu/--mlockall/--prefault-kib\n");
    finish_threads();
    if (telemetry_ptr) telemetry.stop(&error);
    return 2;
  }

  mrm::module::JointModule module(cfg, loop ? loop->module_port() : port.get());
  module.boot();
  // Said once its socket is bound and its boot-up heartbeat is sent (lock-step)
  // or queued for the loop's first period (real-time): mrm-lab starts the
  // master only when every joint has said it (a master's boot timeout must
  // not race the joints' process start-up).
  std::fprintf(stderr, "mrm-joint %d: up on %s (%s)\n", joint, iface.c_str(),
               loop ? "real-time" : "lock-step");
  if (loop) {
    loop->hrt_run(&module, &g_stop);
  } else {
    mrm::runtime::hrt_run_lockstep(&module, port.get(), &clock, bench.safety, telemetry_ptr,
                                   &g_stop);
  }
  // Leaving: the amplifier hears "torque off" now, not after its watchdog.
  module.disable_amplifier();
  if (loop) loop->flush_queued(port.get());
  finish_threads();
  int rc = 0;
  if (telemetry_ptr && !telemetry.stop(&error)) {
    std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
    rc = 1;
  }
  if (bench.bus.authenticate && !keep_epoch(epoch_file, cfg.min_epoch, module.auth_epoch())) rc = 1;
  const mrm::CanCounters port_counters = port->counters();
  print_counters(module, port_counters, stderr);
  if (loop) {
    char who[32];
    std::snprintf(who, sizeof who, "mrm-joint %d", joint);
    print_loop_stats(loop->stats(), loop->options().period_ns, who, stderr);
  }
  if (telemetry.dropped()) {
    std::fprintf(stderr, "mrm-joint %d: telemetry dropped %llu samples (ring full)\n", joint,
                 (unsigned long long)telemetry.dropped());
  }
  if (!stats_path.empty() && !write_stats(stats_path, module, port_counters, loop.get())) {
    std::fprintf(stderr, "mrm-joint: cannot write %s\n", stats_path.c_str());
    rc = 1;
  }
  if (rc == 0 && mrm::stop_signal() != 0) rc = mrm::stop_exit_status();
  return rc;
}
