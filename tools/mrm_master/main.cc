// mrm-master: the CANopen-style bus master of one arm (bus_master.h).
//   mrm-master run --can can0 [--config F] [--realtime] ...   the master
//   mrm-master status --can can0 [--seconds S] [--watch | --until-running N]  the nodes' table
//   mrm-master nmt --can can0 start|stop|preop|reset [--node N] one NMT command
// `run` reads the arm's nodes (1..joints) and its period from the bench file,
// waits for every node's heartbeat, starts them in order, then produces
// SYNC: paced by the cycle's COMMAND frames (--lockstep, default: mrm-sim
// plays the modules, runs are bit-exact to in-process) or on a fixed-rate
// real-time loop (--realtime). Events (boot-ups, starts, lost nodes, EMCYs,
// policy actions) go to stderr, one line each, from a logger thread.
// Exit: 0 done or stopped, 2 bad input, 3 CAN, 4 a node never booted,
// 5 real-time setup failed with --require-rt, 6 a policy halted the arm;
// status: 5 fewer than N nodes running within S with --until-running.
#include <pthread.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "arm_config/config_search.h"
#include "arm_ports/arm_ports.h"
#include "bench_config/config_loader.h"
#include "firmware/protocol/wire_format.h"
#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "hal/socketcan_port.h"
#include "master/bus_master.h"
#include "master/master_loops.h"
#include "master/status_view.h"

namespace {

using namespace mrm::master;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::unique_ptr<mrm::SocketCanPort> open_port(const std::string& iface, bool fd) {
  mrm::SocketCanOptions opts;
  opts.fd_frames = fd;          // CAN FD frames (bench bus.format fd, or --fd)
  opts.rcvbuf_bytes = 4 << 20;  // bursts are queued, drops counted (SO_RXQ_OVFL)
  std::string error;
  auto port = mrm::SocketCanPort::open(iface.c_str(), opts, &error);
  if (!port) std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
  return port;
}

// Prints the master's events as they come (the loop never prints).
void logger(EventRing* ring, const std::atomic<bool>* done) {
  for (;;) {
    MasterEvent e;
    bool any = false;
    while (ring->hrt_pop(&e)) {
      any = true;
      std::fprintf(stderr, "mrm-master: %s\n", describe(e).c_str());
    }
    if (!any && done->load()) return;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

nlohmann::json node_json(const NodeState& n) {
  nlohmann::json j = {{"seen", n.seen},
                      {"nmt", n.heartbeat ? mrm::to_string(n.nmt) : "none"},
                      {"drive_state", mrm::to_string(n.drive.state)},
                      {"fault", mrm::to_string(n.drive.fault)},
                      {"lost", n.lost},
                      {"heartbeats", n.heartbeats},
                      {"commands", n.commands},
                      {"emcys", n.emcys},
                      {"bad_frames", n.bad_frames}};
  if (n.have_emcy) {
    j["last_emcy"] = {{"code", n.last_emcy.error_code},
                      {"fault", mrm::to_string(n.last_emcy.fault)},
                      {"cycle", n.last_emcy.cycle},
                      {"detail", n.last_emcy.detail}};
  }
  return j;
}

bool write_stats(const std::string& path, const BusMaster& m, const MasterStats& s,
                 const LoopOptions& lo, bool realtime, const char* end) {
  nlohmann::json nodes = nlohmann::json::object();
  for (int id = 1; id <= m.options().nodes; ++id) nodes[std::to_string(id)] = node_json(m.node(id));
  const mrm::runtime::LoopStats& l = s.loop;
  nlohmann::json j = {{"mode", realtime ? "realtime" : "lockstep"},
                      {"end", end},
                      {"phase", to_string(m.phase())},
                      {"halt_node", m.halt_node()},
                      {"nodes", nodes}};
  mrm::master::for_each_counter(s, [&j](const mrm::CounterInfo& k, uint64_t v) { j[k.name] = v; });
  if (realtime) {
    j["timing"] = {{"period_us", lo.period_ns / 1e3},
                   {"cycles", l.cycles},
                   {"overruns", l.overruns},
                   {"missed_cycles", l.missed_cycles},
                   {"wake_us",
                    {{"p50", l.wake.hrt_percentile_us(0.5)},
                     {"p99", l.wake.hrt_percentile_us(0.99)},
                     {"p999", l.wake.hrt_percentile_us(0.999)},
                     {"max", l.wake.max_ns / 1e3},
                     {"mean", l.wake.mean_us()},
                     {"overflow", l.wake.overflow}}},
                   {"busy_max_us", l.busy.max_ns / 1e3}};
  }
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  return f.good() && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}

struct RunArgs {
  std::string iface, config, situation, stats;  // iface "": the bench's buses, else can0
  bool realtime = false, lockstep = true, quiet = false;
  double duration = 0, boot_timeout = 10, node_timeout = 0, start_timeout = 0;
  std::string on_lost = "preop-all", on_fault = "preop-all";
  int rt_priority = 0, cpu = -1;
  size_t prefault_kib = 0;
  bool mlock = false, require_rt = false;
};

int cmd_run(const RunArgs& a) {
  mrm::sim::BenchConfig bench;
  std::string error;
  const std::string config = a.config.empty() ? mrm::config::default_bench_config() : a.config;
  if (!mrm::config::load_bench(config, &bench, &error)) {
    std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
    return 2;
  }
  MasterOptions mo;
  mo.nodes = bench.plant.n;
  mo.format = bench.bus.format;
  if (!parse_policy(a.on_lost.c_str(), &mo.on_lost) ||
      !parse_policy(a.on_fault.c_str(), &mo.on_fault)) {
    std::fprintf(stderr,
                 "mrm-master: --on-lost-node / --on-fault: expected preop-all, stop-all "
                 "or ignore\n");
    return 2;
  }
  // Default node timeout: real time, 5 heartbeats' worth of cycles; lock-step,
  // more lost frames in a row than a joint may hold (sensor_fault_cycles + 1):
  // each lost SYNC or COMMAND silences a node for one lock-step wait of the
  // master, a lost SENSOR frame for a sensor deadline. Twice the longest wait
  // (the old default) was two losses in a row: at 1 % random loss
  // (tools/fault-matrix) a lost SYNC then a lost COMMAND read as a lost node
  // and halted the arm about once in 200 cycles.
  const double status_period_s = bench.safety.status_every_cycles * bench.period_s;
  const double node_timeout =
      a.node_timeout > 0 ? a.node_timeout
      : a.realtime       ? std::max(0.5, 5 * status_period_s)
                         : (bench.safety.sensor_fault_cycles + 1.0) * bench.lockstep_timeout_s +
                         bench.safety.sensor_deadline_s;
  mo.node_timeout_ns = static_cast<int64_t>(node_timeout * 1e9);
  // Lock-step: a node's answer to NMT start waits on the same stalls as its
  // COMMANDs, so it gets the node timeout (a fixed 2 s halted the arm at cycle 0
  // in a loaded run of tools/fault-matrix, whose node timeout was 4.5 s).
  const double start_timeout = a.start_timeout > 0 ? a.start_timeout
                               : a.realtime        ? 2.0
                                                   : std::max(2.0, node_timeout);
  mo.start_timeout_ns = static_cast<int64_t>(start_timeout * 1e9);
  LoopOptions lo;
  lo.period_ns = static_cast<int64_t>(std::llround(bench.period_s * 1e9));
  lo.boot_timeout_ns = static_cast<int64_t>(a.boot_timeout * 1e9);
  lo.lockstep_timeout_ns = static_cast<int64_t>(bench.lockstep_timeout_s * 1e9);
  double run_s = a.duration;
  if (run_s <= 0 && !a.situation.empty()) {
    const auto it = bench.situations.find(a.situation);
    if (it == bench.situations.end()) {
      std::fprintf(stderr, "mrm-master: --situation %s: not a situation of %s\n",
                   a.situation.c_str(), config.c_str());
      return 2;
    }
    run_s = it->second.duration_s;
  }
  lo.cycles = run_s > 0 ? static_cast<uint64_t>(std::llround(run_s / bench.period_s)) : 0;

  // The bench's bus(es): one interface, or one per bus of bus.buses (--can
  // vcan0,vcan1); SYNC goes out on every bus from this one loop's clock.
  mrm::config::ArmPorts arm;
  {
    mrm::SocketCanOptions opts;
    opts.rcvbuf_bytes = 4 << 20;  // bursts are queued, drops counted (SO_RXQ_OVFL)
    const std::string can = a.iface.empty() && bench.bus.buses.empty() ? "can0" : a.iface;
    if (!mrm::config::open_arm_ports(bench, can, opts, &arm, &error)) {
      std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
      return 3;
    }
  }
  mrm::CanPort* const port = arm.port;
  std::string ifaces;
  for (const std::string& n : arm.interfaces) ifaces += (ifaces.empty() ? "" : ",") + n;
  // The nodes' EMCY (0x081-0x0FF), COMMAND and STATUS (0x200-0x2FF) and
  // heartbeats (0x700-0x77F) only: the modules' SENSOR frames would cost a
  // wake-up each.
  const mrm::CanFilter filters[] = {{mrm::wire::kEmcyBase, 0x780, false},
                                    {mrm::wire::kCommandBase, 0x700, false},
                                    {mrm::wire::kHeartbeatBase, 0x780, false}};
  if (!port->set_filters(filters, 3)) {
    std::fprintf(stderr, "mrm-master: cannot set CAN filters on %s\n", ifaces.c_str());
    return 3;
  }
  // Signals go to the signal thread only; the loop never sees one.
  sigset_t sigs;
  sigemptyset(&sigs);
  for (int sig : {SIGINT, SIGTERM}) sigaddset(&sigs, sig);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);
  std::atomic<bool> done{false};
  std::thread signals([&] {
    while (!done.load()) {
      const timespec tick{0, 100'000'000};
      const int sig = sigtimedwait(&sigs, nullptr, &tick);
      if (sig == SIGINT || sig == SIGTERM) g_stop.store(true);
    }
  });
  static EventRing events;  // static: 256 events, not on the loop's stack
  std::thread log_thread(logger, &events, &done);
  auto finish = [&] {
    done.store(true);
    signals.join();
    log_thread.join();
  };
  if (a.rt_priority > 0 || a.cpu >= 0 || a.mlock || a.prefault_kib > 0) {
    mrm::RtOptions rt;
    rt.lock_memory = a.mlock;
    rt.fifo_priority = a.rt_priority;
    rt.cpu = a.cpu;
    rt.prefault_stack_kib = a.prefault_kib;
    const mrm::RtResult r = mrm::rt_setup(rt);
    if (!r.ok) {
      std::fprintf(stderr, "mrm-master: real-time setup incomplete%s:\n%s\n",
                   a.require_rt ? " (--require-rt: exiting)" : ", running on without it",
                   r.message.c_str());
      if (a.require_rt) {
        finish();
        return 5;
      }
    }
  }
  if (!a.quiet) {
    std::fprintf(stderr,
                 "mrm-master: %s on %s, %d nodes, period %.0f us, %s, node timeout %.2f s, "
                 "start timeout %.2f s, on lost node %s, on fault %s\n",
                 config.c_str(), ifaces.c_str(), mo.nodes, bench.period_s * 1e6,
                 a.realtime ? "real time" : "lock-step", node_timeout, start_timeout,
                 to_string(mo.on_lost), to_string(mo.on_fault));
  }
  mrm::MonotonicClock clock;
  BusMaster master(mo, port, &events);
  MasterStats stats;
  const LoopEnd end = a.realtime ? run_realtime_master(&master, port, &clock, lo, &g_stop, &stats)
                                 : run_lockstep_master(&master, port, &clock, lo, &g_stop, &stats);
  // Leaving (done, stopped or halted): every node pre-operational, amplifiers off.
  if (end != LoopEnd::kBootTimeout) master.send_nmt_all(mrm::NmtCommand::kEnterPreOperational);
  finish();
  int rc = 0;
  const char* end_name = end == LoopEnd::kDone      ? "done"
                         : end == LoopEnd::kStopped ? "stopped"
                                                    : "boot_timeout";
  if (end == LoopEnd::kBootTimeout) {
    for (int id = 1; id <= mo.nodes; ++id) {
      if (!master.node(id).heartbeat)
        std::fprintf(stderr, "mrm-master: node %d sent no heartbeat within %.1f s on %s\n", id,
                     a.boot_timeout, ifaces.c_str());
    }
    rc = 4;
  } else if (master.phase() == Phase::kHalted) {
    std::fprintf(stderr, "mrm-master: the arm was halted by a policy (cause: node %u)\n",
                 master.halt_node());
    rc = 6;
  }
  if (!a.quiet) print_node_table(master, clock.hrt_now_ns(), stderr);
  stats.nmt_tx_failures = master.nmt_tx_failures();
  std::fprintf(stderr,
               "mrm-master: %s after %llu SYNC (tx failures %llu), lock-step timeouts %llu, "
               "frames %llu\n",
               end_name, (unsigned long long)stats.syncs,
               (unsigned long long)stats.sync_tx_failures,
               (unsigned long long)stats.lockstep_timeouts, (unsigned long long)stats.frames);
  if (a.realtime) mrm::runtime::print_loop_stats(stats.loop, lo.period_ns, "mrm-master", stderr);
  if (!a.stats.empty() && !write_stats(a.stats, master, stats, lo, a.realtime, end_name)) {
    std::fprintf(stderr, "mrm-master: cannot write %s\n", a.stats.c_str());
    if (rc == 0) rc = 1;
  }
  return rc;
}

// Nodes the view shows running: NMT operational, the drive enabled, no fault.
int running_nodes(const BusMaster& view) {
  int count = 0;
  for (int id = 1; id <= kMaxNodes; ++id) {
    const NodeState& n = view.node(id);
    if (n.seen && n.heartbeat && n.nmt == mrm::NmtState::kOperational && n.have_status &&
        n.drive.state == mrm::DriveState::kOperationEnabled &&
        n.drive.fault == mrm::FaultCode::kNone)
      ++count;
  }
  return count;
}

// until_running > 0: stop listening as soon as that many nodes run (a script's
// "is the arm up?", race-free however short the run: each joint's heartbeat
// announces its NMT change at once), exit 5 if they do not within `seconds`.
int cmd_status(const std::string& iface, double seconds, bool watch, bool fd, int until_running) {
  auto port = open_port(iface, fd);
  if (!port) return 3;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  MasterOptions mo;
  mo.nodes = 0;  // an observer: every node that speaks is shown
  mo.format = fd ? mrm::wire::BusFormat::kFd : mrm::wire::BusFormat::kClassic;
  BusMaster view(mo, nullptr, nullptr);
  mrm::MonotonicClock clock;
  const bool tty = watch && isatty(STDOUT_FILENO);
  int64_t next_draw = clock.hrt_now_ns() + 500'000'000;
  const int64_t until = clock.hrt_now_ns() + static_cast<int64_t>(seconds * 1e9);
  while (!g_stop.load() && (watch || clock.hrt_now_ns() < until)) {
    mrm::RxFrame rx;
    if (port->hrt_receive(&rx, 50'000'000) == mrm::CanRxResult::kFrame) {
      view.on_frame(rx.frame, clock.hrt_now_ns());
      if (until_running > 0 && running_nodes(view) >= until_running) break;
    }
    if (watch && clock.hrt_now_ns() >= next_draw) {
      if (tty) std::fputs("\033[H\033[2J", stdout);
      print_node_table(view, clock.hrt_now_ns(), stdout);
      std::fflush(stdout);
      next_draw += 500'000'000;
    }
  }
  if (!watch) print_node_table(view, clock.hrt_now_ns(), stdout);
  if (until_running > 0 && running_nodes(view) < until_running) {
    std::fprintf(stderr, "mrm-master status: %d of %d node(s) running on %s within %.1f s\n",
                 running_nodes(view), until_running, iface.c_str(), seconds);
    return 5;
  }
  for (int id = 1; id <= kMaxNodes; ++id) {
    if (view.node(id).seen) return 0;
  }
  std::fprintf(stderr, "mrm-master status: no node sent anything on %s within %.1f s\n",
               iface.c_str(), seconds);
  return 4;
}

int cmd_nmt(const std::string& iface, const std::string& what, int node, bool fd) {
  const mrm::NmtCommand c = what == "start"   ? mrm::NmtCommand::kStart
                            : what == "stop"  ? mrm::NmtCommand::kStop
                            : what == "preop" ? mrm::NmtCommand::kEnterPreOperational
                                              : mrm::NmtCommand::kResetNode;
  auto port = open_port(iface, fd);
  if (!port) return 3;
  mrm::CanFrame f;
  mrm::encode_nmt(mrm::NmtMsg{c, static_cast<uint8_t>(node)}, &f,
                  fd ? mrm::wire::BusFormat::kFd : mrm::wire::BusFormat::kClassic);
  if (port->hrt_send(f) != mrm::CanTxResult::kOk) {
    std::fprintf(stderr, "mrm-master nmt: %s refused the frame\n", iface.c_str());
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mrm-master: the CANopen-style bus master of one arm (SYNC, NMT, heartbeat and "
      "EMCY watch). Bench file search order: --config, $MRM_CONFIG, "
      "/etc/mrm/bench_2joint.yaml, <executable>/../config/bench_2joint.yaml."};
  app.require_subcommand(1);
  RunArgs a;
  CLI::App* run = app.add_subcommand("run", "Be the arm's master until stopped (or --duration).");
  run->add_option("--can", a.iface,
                  "CAN interface, or one per bus of the bench (bus.buses), e.g. vcan0,vcan1 "
                  "(default: the bench's bus.buses interfaces, else can0)");
  run->add_option("--config", a.config, "bench file (its joints are the nodes 1..N)")
      ->check(CLI::ExistingFile);
  auto* ls = run->add_flag("--lockstep", a.lockstep,
                           "SYNC k+1 once every node's COMMAND for k is in (default)");
  run->add_flag("--realtime", a.realtime, "SYNC on a fixed-rate loop at the bench's period")
      ->excludes(ls);
  run->add_option("--duration", a.duration,
                  "stop after this many seconds of SYNC (cycles x period)")
      ->check(CLI::PositiveNumber);
  run->add_option("--situation", a.situation, "without --duration: stop after this situation's");
  run->add_option("--boot-timeout", a.boot_timeout, "seconds to wait for every node's heartbeat")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  run->add_option("--node-timeout", a.node_timeout,
                  "a node silent this long is lost (default: real time max(0.5 s, 5 heartbeat "
                  "periods); lock-step (N+1) lock-step timeouts + the sensor deadline)")
      ->check(CLI::PositiveNumber);
  run->add_option("--start-timeout", a.start_timeout,
                  "seconds from a node's NMT start to its operational heartbeat (default: "
                  "real time 2 s; lock-step the node timeout, at least 2 s)")
      ->check(CLI::PositiveNumber);
  run->add_option("--on-lost-node", a.on_lost, "preop-all | stop-all | ignore")
      ->capture_default_str();
  run->add_option("--on-fault", a.on_fault,
                  "on an EMCY with a fault (or a failed start): preop-all | stop-all | ignore")
      ->capture_default_str();
  run->add_option("--stats", a.stats, "write counters, nodes and SYNC timing as JSON on exit");
  run->add_option("--rt-priority", a.rt_priority, "SCHED_FIFO priority of the SYNC loop")
      ->check(CLI::Range(1, 99));
  run->add_option("--cpu", a.cpu, "pin the SYNC loop to this CPU")->check(CLI::NonNegativeNumber);
  run->add_flag("--mlockall", a.mlock, "lock all memory");
  run->add_option("--prefault-kib", a.prefault_kib, "pre-fault this much stack (KiB)");
  run->add_flag("--require-rt", a.require_rt, "exit (status 5) if a real-time step fails");
  run->add_flag("--quiet", a.quiet, "no start line and no table at the end");

  std::string s_iface = "can0";
  double s_seconds = 1.5;
  bool s_watch = false, s_fd = false, n_fd = false;
  CLI::App* status = app.add_subcommand("status", "Listen and print every node's state.");
  status->add_option("--can", s_iface, "CAN interface")->capture_default_str();
  status->add_option("--seconds", s_seconds, "listen this long (heartbeats come every 100 ms)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  status->add_flag("--watch", s_watch, "a live table, redrawn twice a second, until Ctrl-C");
  status->add_flag("--fd", s_fd, "the bus runs CAN FD (bench bus.format fd)");
  int s_until_running = 0;
  status
      ->add_option("--until-running", s_until_running,
                   "stop as soon as N nodes are operational, drive enabled, no fault, and print "
                   "the table; exit 5 if not within --seconds")
      ->check(CLI::Range(1, kMaxNodes))
      ->excludes("--watch");

  std::string n_iface = "can0", n_what;
  int n_node = 0;
  CLI::App* nmt = app.add_subcommand("nmt", "Send one NMT command (reset clears a latched fault).");
  nmt->add_option("--can", n_iface, "CAN interface")->capture_default_str();
  nmt->add_option("command", n_what, "start | stop | preop | reset")
      ->required()
      ->check(CLI::IsMember({"start", "stop", "preop", "reset"}));
  nmt->add_option("--node", n_node, "node id 1..63, 0 = all")->check(CLI::Range(0, 63));
  nmt->add_flag("--fd", n_fd, "send it as a CAN FD frame (bench bus.format fd)");
  CLI11_PARSE(app, argc, argv);
  if (run->parsed()) return cmd_run(a);
  if (status->parsed()) return cmd_status(s_iface, s_seconds, s_watch, s_fd, s_until_running);
  return cmd_nmt(n_iface, n_what, n_node, n_fd);
}
