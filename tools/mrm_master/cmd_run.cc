// SPDX-License-Identifier: Apache-2.0
// mrm-master run: the bench file gives the nodes (1..joints), the period and
// the timeouts; the master boots and starts the nodes and produces SYNC on
// this thread (lock-step or real time) until the run's cycles or a stop,
// while a signal thread and an event logger thread do what the loop must not.
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <thread>

#include "arm_config/arm_loader.h"
#include "arm_config/config_search.h"
#include "arm_config/epoch_file.h"
#include "arm_ports/arm_ports.h"
#include "firmware/protocol/wire_format.h"
#include "hal/monotonic_clock.h"
#include "hal/rt_setup.h"
#include "hal/stop_signals.h"
#include "master/bus_master.h"
#include "master/master_loops.h"
#include "master/status_view.h"
#include "tools/mrm_master/commands.h"
#include "tools/mrm_master/run_stats.h"

namespace mrm::master {

namespace {

std::atomic<bool>& g_stop = mrm::stop_flag();

// The bench file: --config, else the search order (arm_config/config_search.h).
bool load_config(const RunArgs& a, mrm::arm::ArmConfig* bench, std::string* config) {
  std::string error;
  *config = a.config.empty() ? mrm::config::default_bench_config() : a.config;
  if (!mrm::config::load_arm(*config, bench, &error)) {
    std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
    return false;
  }
  return true;
}

// The master's options and the timeouts they hold (seconds, for the start line).
struct MasterSetup {
  MasterOptions mo;
  double node_timeout = 0, start_timeout = 0;
};

// Wall seconds between SYNCs: --sync-period, else the bench's control period.
double sync_period_s(const RunArgs& a, const mrm::arm::ArmConfig& bench) {
  return a.sync_period > 0 ? a.sync_period : bench.period_s;
}

bool master_setup(const RunArgs& a, const mrm::arm::ArmConfig& bench, MasterSetup* s) {
  MasterOptions& mo = s->mo;
  mo.nodes = bench.n();
  mo.format = bench.bus.format;
  if (bench.bus.authenticate) {  // the record was checked by the loader (every node's key)
    mo.authenticate = true;
    mo.epoch = bench.bus.epoch;  // replaced by the kept boot count (boot_epoch)
    for (const auto& [node, key] : bench.bus.keys) {
      if (node <= mrm::master::kMaxNodes) std::copy(key.begin(), key.end(), mo.keys[node]);
    }
  }
  if (!parse_policy(a.on_lost.c_str(), &mo.on_lost) ||
      !parse_policy(a.on_fault.c_str(), &mo.on_fault)) {
    std::fprintf(stderr,
                 "mrm-master: --on-lost-node / --on-fault: expected preop-all, stop-all "
                 "or ignore\n");
    return false;
  }
  // Default node timeout: real time, 5 heartbeats' worth of cycles; lock-step,
  // more lost frames in a row than a joint may hold (sensor_fault_cycles + 1):
  // each lost SYNC or COMMAND silences a node for one lock-step wait of the
  // master, a lost SENSOR frame for a sensor deadline. Twice the longest wait
  // (the old default) was two losses in a row: at 1 % random loss
  // (tools/fault-matrix) a lost SYNC then a lost COMMAND read as a lost node
  // and halted the arm about once in 200 cycles.
  const double status_period_s = bench.safety.status_every_cycles * sync_period_s(a, bench);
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
  s->node_timeout = node_timeout;
  s->start_timeout = start_timeout;
  return true;
}

// The master's boot count (arm_config/epoch_file.h), kept durably before the
// first SYNC: each boot signs under an epoch no earlier boot used, so frames
// recorded in an earlier boot are stale to every node that saw this one.
bool boot_epoch(const RunArgs& a, const mrm::arm::ArmConfig& bench, MasterOptions* mo) {
  if (!bench.bus.authenticate) return true;
  const std::string path =
      a.epoch_file.empty() ? mrm::arm::epoch_file_for(bench.bus.key_file) : a.epoch_file;
  std::string note, error;
  if (!mrm::arm::next_boot_epoch(path, &mo->epoch, &note, &error)) {
    std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
    return false;
  }
  if (!note.empty()) std::fprintf(stderr, "mrm-master: %s\n", note.c_str());
  if (!a.quiet) std::fprintf(stderr, "mrm-master: boot epoch %u\n", mo->epoch);
  return true;
}

// The loop's period, timeouts and cycles (--duration, else the situation's).
bool loop_options(const RunArgs& a, const mrm::arm::ArmConfig& bench, const std::string& config,
                  LoopOptions* lo) {
  lo->period_ns = static_cast<int64_t>(std::llround(sync_period_s(a, bench) * 1e9));
  lo->boot_timeout_ns = static_cast<int64_t>(a.boot_timeout * 1e9);
  lo->lockstep_timeout_ns = static_cast<int64_t>(bench.lockstep_timeout_s * 1e9);
  double run_s = a.duration;
  if (!a.situation.empty()) {  // checked with --duration too: a wrong name is never ignored
    const auto it = bench.situations.find(a.situation);
    if (it == bench.situations.end()) {
      std::fprintf(stderr, "mrm-master: --situation %s: not a situation of %s\n",
                   a.situation.c_str(), config.c_str());
      return false;
    }
    if (run_s <= 0) run_s = it->second.duration_s;
  }
  lo->cycles = run_s > 0 ? static_cast<uint64_t>(std::llround(run_s / bench.period_s)) : 0;
  return true;
}

// The bench's bus(es): one interface, or one per bus of bus.buses (--can
// vcan0,vcan1); SYNC goes out on every bus from this one loop's clock.
// *ifaces: their names, comma-separated.
bool open_buses(const RunArgs& a, const mrm::arm::ArmConfig& bench, mrm::config::ArmPorts* arm,
                std::string* ifaces) {
  std::string error;
  {
    mrm::SocketCanOptions opts;
    opts.rcvbuf_bytes = 4 << 20;  // bursts are queued, drops counted (SO_RXQ_OVFL)
    const std::string can = a.iface.empty() && bench.bus.buses.empty() ? "can0" : a.iface;
    if (!mrm::config::open_arm_ports(bench, can, opts, arm, &error)) {
      std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
      return false;
    }
  }
  for (const std::string& n : arm->interfaces) *ifaces += (ifaces->empty() ? "" : ",") + n;
  // The nodes' EMCY (0x081-0x0FF), COMMAND and STATUS (0x200-0x2FF) and
  // heartbeats (0x700-0x77F) only: the modules' SENSOR frames would cost a
  // wake-up each.
  const mrm::CanFilter filters[] = {{mrm::wire::kEmcyBase, 0x780, false},
                                    {mrm::wire::kCommandBase, 0x700, false},
                                    {mrm::wire::kHeartbeatBase, 0x780, false}};
  if (!arm->port->set_filters(filters, 3)) {
    std::fprintf(stderr, "mrm-master: cannot set CAN filters on %s\n", ifaces->c_str());
    return false;
  }
  return true;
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

// The threads beside the loop: SIGHUP / SIGINT / SIGTERM go to the signal thread only
// (the loop never sees one) and set g_stop; the logger prints the events.
// Start before any other thread, so that every thread inherits the mask.
class BesideTheLoop {
 public:
  explicit BesideTheLoop(EventRing* events) {
    sigemptyset(&sigs_);
    mrm::add_stop_signals(&sigs_);
    pthread_sigmask(SIG_BLOCK, &sigs_, nullptr);
    signals_ = std::thread([this] {
      while (!done_.load()) {
        const timespec tick{0, 100'000'000};
        const int sig = sigtimedwait(&sigs_, nullptr, &tick);
        if (mrm::is_stop_signal(sig)) mrm::note_stop_signal(sig);
      }
    });
    log_ = std::thread(logger, events, &done_);
  }
  BesideTheLoop(const BesideTheLoop&) = delete;
  BesideTheLoop& operator=(const BesideTheLoop&) = delete;
  ~BesideTheLoop() { finish(); }
  // Ends both once the logger printed every event.
  void finish() {
    if (!signals_.joinable()) return;
    done_.store(true);
    signals_.join();
    log_.join();
  }

 private:
  sigset_t sigs_;
  std::atomic<bool> done_{false};
  std::thread signals_, log_;
};

// The real-time steps asked for; false when one failed and --require-rt.
bool real_time_setup(const RunArgs& a) {
  if (a.rt_priority <= 0 && a.cpu < 0 && !a.mlock && a.prefault_kib == 0) return true;
  mrm::RtOptions rt;
  rt.lock_memory = a.mlock;
  rt.fifo_priority = a.rt_priority;
  rt.cpu = a.cpu;
  rt.prefault_stack_kib = a.prefault_kib;
  const mrm::RtResult r = mrm::rt_setup(rt);
  if (r.ok) return true;
  std::fprintf(stderr, "mrm-master: real-time setup incomplete%s:\n%s\n",
               a.require_rt ? " (--require-rt: exiting)" : ", running on without it",
               r.message.c_str());
  return !a.require_rt;
}

// How the run ended, on stderr and in --stats; the exit status.
int report(const RunArgs& a, const BusMaster& master, MasterStats stats, const LoopOptions& lo,
           LoopEnd end, const std::string& ifaces, mrm::Clock* clock) {
  int rc = 0;
  const char* end_name = end == LoopEnd::kDone      ? "done"
                         : end == LoopEnd::kStopped ? "stopped"
                                                    : "boot_timeout";
  if (end == LoopEnd::kBootTimeout) {
    for (int id = 1; id <= master.options().nodes; ++id) {
      if (!master.node(id).heartbeat)
        std::fprintf(stderr, "mrm-master: node %d sent no heartbeat within %.1f s on %s\n", id,
                     a.boot_timeout, ifaces.c_str());
    }
    rc = 4;
  } else if (master.phase() == Phase::kHalted) {
    const MasterEvent::Kind why = master.halt_reason();
    std::fprintf(stderr, "mrm-master: the arm was halted by a policy (cause: node %u, %s)\n",
                 master.halt_node(),
                 why == MasterEvent::kLost           ? "lost"
                 : why == MasterEvent::kRebooted     ? "rebooted"
                 : why == MasterEvent::kEmcy         ? "its EMCY"
                 : why == MasterEvent::kStartTimeout ? "not operational after its start"
                 : why == MasterEvent::kDuplicate    ? "two nodes with its id"
                                                     : "policy");
    rc = 6;
  }
  if (!a.quiet) print_node_table(master, clock->hrt_now_ns(), stderr);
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

}  // namespace

int cmd_run(const RunArgs& a) {
  mrm::arm::ArmConfig bench;
  std::string config;
  if (!load_config(a, &bench, &config)) return 2;
  MasterSetup setup;
  LoopOptions lo;
  if (!master_setup(a, bench, &setup) || !loop_options(a, bench, config, &lo)) return 2;
  if (!boot_epoch(a, bench, &setup.mo)) return 2;
  mrm::config::ArmPorts arm;
  std::string ifaces;
  if (!open_buses(a, bench, &arm, &ifaces)) return 3;
  const MasterOptions& mo = setup.mo;
  mrm::CanPort* const port = arm.port;
  static EventRing events;  // static: 256 events, not on the loop's stack
  BesideTheLoop beside(&events);
  if (!real_time_setup(a)) return 5;
  if (!a.quiet) {
    std::fprintf(stderr,
                 "mrm-master: %s on %s, %d nodes, period %.0f us, %s, node timeout %.2f s, "
                 "start timeout %.2f s, on lost node %s, on fault %s\n",
                 config.c_str(), ifaces.c_str(), mo.nodes, bench.period_s * 1e6,
                 a.realtime ? "real time" : "lock-step", setup.node_timeout, setup.start_timeout,
                 to_string(mo.on_lost), to_string(mo.on_fault));
  }
  mrm::MonotonicClock clock;
  BusMaster master(mo, port, &events);
  MasterStats stats;
  const LoopEnd end = a.realtime
                          ? hrt_run_realtime_master(&master, port, &clock, lo, &g_stop, &stats)
                          : hrt_run_lockstep_master(&master, port, &clock, lo, &g_stop, &stats);
  // Leaving (done, stopped or halted): every node pre-operational, amplifiers off.
  if (end != LoopEnd::kBootTimeout) master.hrt_send_nmt_all(mrm::NmtCommand::kEnterPreOperational);
  beside.finish();
  const int rc = report(a, master, stats, lo, end, ifaces, &clock);
  return rc == 0 && mrm::stop_signal() != 0 ? mrm::stop_exit_status() : rc;
}

}  // namespace mrm::master
