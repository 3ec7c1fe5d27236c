// mrm-joint: one joint module's controller as a process on a CAN bus.
//   mrm-joint --joint 1 --can vcan0 --situation delighting [--controller adrc]
// It reads only its own joint's frames (decentralized), answers every SYNC
// with a torque command, reports STATUS/heartbeat/EMCY, and on SIGINT/SIGTERM
// prints its counters and exits.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "firmware/protocol/wire_format.h"
#include "hal/monotonic_clock.h"
#include "hal/socketcan_port.h"
#include "sim_bus/lockstep_runner.h"
#include "tools/common/config_loader.h"
#include "tools/mrm_joint/lockstep_driver.h"
#include "tools/mrm_joint/telemetry.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

void print_counters(const mrm::module::JointModule& m, FILE* out) {
  const mrm::module::ModuleCounters& c = m.counters();
  std::fprintf(out,
               "mrm-joint %u: state=%s fault=%s cycles=%llu held=%llu rejected=%llu (crc=%llu "
               "len=%llu stale=%llu field=%llu unknown=%llu) late=%llu commands=%llu tx_fail=%llu\n",
               m.node(), mrm::to_string(m.drive_state()), mrm::to_string(m.fault()),
               (unsigned long long)c.cycles, (unsigned long long)c.held_cycles,
               (unsigned long long)c.rejected_frames, (unsigned long long)c.bad_crc,
               (unsigned long long)c.bad_length, (unsigned long long)c.stale,
               (unsigned long long)c.bad_field, (unsigned long long)c.unknown_id,
               (unsigned long long)c.late, (unsigned long long)c.commands_sent,
               (unsigned long long)c.tx_failures);
}

bool write_stats(const std::string& path, const mrm::module::JointModule& m) {
  const mrm::module::ModuleCounters& c = m.counters();
  nlohmann::json j = {{"joint", m.node()},
                      {"drive_state", mrm::to_string(m.drive_state())},
                      {"fault", mrm::to_string(m.fault())},
                      {"cycles", c.cycles},
                      {"held_cycles", c.held_cycles},
                      {"rejected_frames", c.rejected_frames},
                      {"bad_crc", c.bad_crc},
                      {"bad_length", c.bad_length},
                      {"stale", c.stale},
                      {"bad_field", c.bad_field},
                      {"unknown_id", c.unknown_id},
                      {"late", c.late},
                      {"commands_sent", c.commands_sent},
                      {"tx_failures", c.tx_failures},
                      {"faults", c.faults},
                      {"syncs", c.syncs}};
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  return f.good() && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mrm-joint: one joint module's decentralized robust ADRC controller on a CAN bus."};
  int joint = 1;
  std::string iface = "vcan0", config = MRM_DEFAULT_CONFIG, situation = "delighting",
              controller = "adrc", log_path, stats_path;
  bool lockstep = true, realtime = false, auto_start = false;
  app.add_option("--joint", joint, "joint number N (1-based); its CAN node id is N")->required()
      ->check(CLI::Range(1, 63));
  app.add_option("--can", iface, "CAN interface (vcan0, can0)")->capture_default_str();
  app.add_option("--config", config, "bench file (YAML)")->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--situation", situation,
                 "situation whose control condition and trajectory this joint runs")
      ->capture_default_str();
  app.add_option("--controller", controller, "adrc | baseline-sgn | baseline-sat")
      ->capture_default_str();
  auto* ls = app.add_flag("--lockstep", lockstep, "clock from the simulator's SYNC (default)");
  app.add_flag("--realtime", realtime, "fixed-rate loop on CLOCK_MONOTONIC (see tools/loop-latency)")
      ->excludes(ls);
  app.add_flag("--auto-start", auto_start, "go operational without waiting for NMT start");
  app.add_option("--log", log_path, "write per-cycle telemetry CSV here (through a lock-free ring)");
  app.add_option("--stats", stats_path, "write the counters as JSON here on exit");
  CLI11_PARSE(app, argc, argv);

  mrm::sim::BenchConfig bench;
  std::string error;
  if (!mrm::config::load_bench(config, &bench, &error)) {
    std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
    return 2;
  }
  if (!bench.situations.count(situation)) {
    std::fprintf(stderr, "mrm-joint: --situation %s: not a situation of %s\n", situation.c_str(),
                 config.c_str());
    return 2;
  }
  if (joint > bench.plant.n) {
    std::fprintf(stderr, "mrm-joint: --joint %d: the bench %s has %d joints\n", joint,
                 config.c_str(), bench.plant.n);
    return 2;
  }
  mrm::control::ControllerKind kind;
  if (!mrm::control::parse_controller_kind(controller.c_str(), &kind)) {
    std::fprintf(stderr, "mrm-joint: --controller %s: expected adrc, baseline-sgn or baseline-sat\n",
                 controller.c_str());
    return 2;
  }
  if (realtime) {
    std::fprintf(stderr, "mrm-joint: --realtime is not in this build yet; use --lockstep\n");
    return 2;
  }
  const mrm::sim::Situation& sit = bench.situations.at(situation);
  mrm::module::JointModuleConfig cfg = mrm::sim::joint_module_config(bench, sit, joint - 1, kind);
  cfg.auto_start = auto_start;

  mrm::SocketCanOptions opts;
  auto port = mrm::SocketCanPort::open(iface.c_str(), opts, &error);
  if (!port) {
    std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
    return 3;
  }
  // Decentralized: the kernel hands this process only NMT, SYNC and its own
  // joint's SENSOR frames (every other frame would cost a wake-up per cycle).
  const mrm::CanFilter filters[] = {{mrm::wire::kNmtId, 0x7FF, false},
                                    {mrm::wire::kSyncId, 0x7FF, false},
                                    {mrm::sensor_id(static_cast<uint8_t>(joint)), 0x7FF, false}};
  if (!port->set_filters(filters, 3)) {
    std::fprintf(stderr, "mrm-joint: cannot set CAN filters on %s\n", iface.c_str());
    return 3;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  mrm::joint::TelemetryLogger telemetry;
  if (!log_path.empty() && !telemetry.start(log_path, &error)) {
    std::fprintf(stderr, "mrm-joint: --log: %s\n", error.c_str());
    return 2;
  }
  mrm::MonotonicClock clock;
  mrm::module::JointModule module(cfg, port.get());
  module.boot();
  const mrm::joint::DriverStats st = mrm::joint::run_lockstep(
      &module, port.get(), &clock, bench.safety, log_path.empty() ? nullptr : &telemetry, &g_stop);
  int rc = 0;
  if (!log_path.empty() && !telemetry.stop(&error)) {
    std::fprintf(stderr, "mrm-joint: %s\n", error.c_str());
    rc = 1;
  }
  print_counters(module, stderr);
  if (telemetry.dropped()) {
    std::fprintf(stderr, "mrm-joint %d: telemetry dropped %llu samples (ring full)\n", joint,
                 (unsigned long long)telemetry.dropped());
  }
  (void)st;
  if (!stats_path.empty() && !write_stats(stats_path, module)) {
    std::fprintf(stderr, "mrm-joint: cannot write %s\n", stats_path.c_str());
    rc = 1;
  }
  return rc;
}
