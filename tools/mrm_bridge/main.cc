// SPDX-License-Identifier: Apache-2.0
// mrm-bridge: the arm's bus(es), live, for Foxglove Studio (bridge/bus_bridge.h).
//   mrm-bridge --config config/chain_6joint.yaml --can vcan0 --port 8765
// then in Foxglove Studio: Open connection, Foxglove WebSocket, ws://HOST:8765.
#include <sys/resource.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "arm_config/arm_loader.h"
#include "arm_config/config_search.h"
#include "bridge/bus_bridge.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
double seconds(const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mrm-bridge: listens on the arm's CAN bus(es), sends nothing, and serves every joint's "
      "decoded frames over the Foxglove WebSocket protocol (foxglove.websocket.v1) to Foxglove "
      "Studio and other clients. Channel /bridge/status: frames, refusals, drops, clients, a "
      "quiet bus, silent joints. Stops on SIGINT / SIGTERM and prints its counters."};
  std::string config = mrm::config::default_bench_config(), stats;
  mrm::bridge::BridgeSpec spec;
  double duration_s = 0;
  app.add_option("--config", config, "arm or bench file: its joints are the nodes 1..N")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  app.add_option("--can", spec.can,
                 "interface(s), one per bus: vcan0 or vcan0,vcan1 "
                 "(default: the file's bus plan)");
  app.add_option("--port", spec.port, "TCP port to serve on (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--host", spec.host, "address to listen on (default: every IPv4 address)");
  app.add_option("--silent-after", spec.silent_after_s,
                 "a joint (the bus) without a frame this long [s] is reported silent (quiet)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", duration_s, "stop after this many seconds (default: on a signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stats", stats, "write the counters here as JSON when stopping");
  app.add_option("--mcap", spec.mcap_path,
                 "record every message of every channel into this MCAP file (FILE.tmp until "
                 "stopped, then renamed)");
  std::string situation, controller = "adrc";
  app.add_option("--situation", situation,
                 "re-run each joint's firmware on the frames (as mrm-joint runs it for this "
                 "situation): tracking error, ESO states (disturbance estimate), ... on "
                 "/joint<N>/shadow");
  app.add_option("--controller", controller,
                 "adrc | baseline-sgn | baseline-sat (with --situation)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  mrm::arm::ArmConfig arm;
  std::string error;
  if (!mrm::config::load_arm(config, &arm, &error)) {
    std::fprintf(stderr, "mrm-bridge: %s\n", error.c_str());
    return 2;
  }
  if (!situation.empty()) {
    spec.situation = mrm::config::find_situation(arm, situation, &error);
    if (!spec.situation) {
      std::fprintf(stderr, "mrm-bridge: %s\n", error.c_str());
      return 2;
    }
    if (!mrm::control::parse_controller_kind(controller.c_str(), &spec.controller)) {
      std::fprintf(stderr,
                   "mrm-bridge: --controller %s: expected adrc, baseline-sgn or "
                   "baseline-sat\n",
                   controller.c_str());
      return 2;
    }
  }
  spec.arm = &arm;
  mrm::bridge::BusBridge bridge;
  if (!bridge.start(spec, &error)) {
    std::fprintf(stderr, "mrm-bridge: %s\n", error.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::printf("mrm-bridge: serving %s (%d joints) on ws://%s:%d\n", arm.name.c_str(), arm.n(),
              spec.host.empty() ? "0.0.0.0" : spec.host.c_str(), bridge.port());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread timer;
  if (duration_s > 0) {
    timer = std::thread([&] {
      while (!g_stop &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() <
                 duration_s) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      g_stop = true;
    });
  }
  bridge.run(&g_stop);
  if (timer.joinable()) timer.join();
  int rc = 0;
  if (!bridge.close_recording(&error)) {
    std::fprintf(stderr, "mrm-bridge: %s\n", error.c_str());
    rc = 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu = seconds(ru.ru_utime) + seconds(ru.ru_stime);
  const auto c = bridge.counters();
  const auto& s = bridge.server_counters();
  std::string refused;
  for (const auto& [why, n] : c.refused) refused += ", " + why + " " + std::to_string(n);
  std::printf(
      "mrm-bridge: %llu frames, %llu decoded, refused: %llu%s; drops %llu (queue %llu, kernel "
      "%llu, clients %llu); %llu messages sent; clients %llu, refused %llu, client errors %llu "
      "(%llu closed); cpu %.3f s in %.3f s wall\n",
      static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.decoded),
      static_cast<unsigned long long>(c.frames - c.decoded), refused.c_str(),
      static_cast<unsigned long long>(bridge.drops()),
      static_cast<unsigned long long>(c.queue_drops),
      static_cast<unsigned long long>(c.kernel_drops), static_cast<unsigned long long>(s.dropped),
      static_cast<unsigned long long>(s.sent), static_cast<unsigned long long>(s.clients),
      static_cast<unsigned long long>(s.refused_clients),
      static_cast<unsigned long long>(s.client_errors),
      static_cast<unsigned long long>(s.closed_for_errors), cpu, wall);
  if (!stats.empty()) {
    nlohmann::json j = nlohmann::json::parse(bridge.status_json());
    j["cpu_s"] = cpu;
    j["wall_s"] = wall;
    std::ofstream(stats) << j.dump(2) << "\n";
  }
  return rc;
}
