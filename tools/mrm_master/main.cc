// SPDX-License-Identifier: Apache-2.0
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
// Exit: 0 done, 1 --stats not written, 2 bad input, 3 CAN, 4 a node never
// booted, 5 real-time setup failed with --require-rt, 6 a policy halted the
// arm, 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it; status: 5 fewer
// than N nodes running within S with --until-running.
#include <CLI/CLI.hpp>

#include "cli/args.h"
#include "cli/parse.h"
#include "cli/ranges.h"

#include "master/bus_master.h"
#include "tools/mrm_master/cmd_identify.h"
#include "tools/mrm_master/commands.h"

int main(int argc, char** argv) {
  using namespace mrm::master;
  using mrm::cli::add_number;
  // A timeout of the master's: past a minute a node is not late but gone.
  const mrm::cli::Range timeout{0, 60, "s", true};
  const std::vector<std::string> policies = {"preop-all", "stop-all", "ignore"};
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
      ->check(mrm::cli::input_file(false));
  auto* ls = run->add_flag("--lockstep", a.lockstep,
                           "SYNC k+1 once every node's COMMAND for k is in (default)");
  run->add_flag("--realtime", a.realtime, "SYNC on a fixed-rate loop at the bench's period")
      ->excludes(ls);
  // A platform that cannot pace the bench's rate (user-mode Linux, 100 Hz
  // timer: tools/soak) still runs the arm on a free-running clock: each SYNC
  // stays one control period of the law and the plant, only the wall time
  // between them grows.
  add_number(run, "--sync-period", &a.sync_period, {0, 10.0, "s", true, "10 s"},
             "--realtime: wall time between SYNCs (default: the bench's period)")
      ->needs(run->get_option("--realtime"));
  add_number(run, "--duration", &a.duration, {0, 30 * 86400.0, "s", true, "30 days"},
             "stop after this many seconds of SYNC (cycles x period)");
  run->add_option("--situation", a.situation, "without --duration: stop after this situation's");
  add_number(run, "--boot-timeout", &a.boot_timeout, mrm::cli::kWaitSeconds,
             "seconds to wait for every node's heartbeat")
      ->capture_default_str();
  add_number(run, "--node-timeout", &a.node_timeout, timeout,
             "a node silent this long is lost (default: real time max(0.5 s, 5 heartbeat "
             "periods); lock-step (N+1) lock-step timeouts + the sensor deadline)");
  add_number(run, "--start-timeout", &a.start_timeout, timeout,
             "seconds from a node's NMT start to its operational heartbeat (default: "
             "real time 2 s; lock-step the node timeout, at least 2 s)");
  mrm::cli::add_choice(run, "--on-lost-node", &a.on_lost, policies, "when a node is lost")
      ->capture_default_str();
  mrm::cli::add_choice(run, "--on-fault", &a.on_fault, policies,
                       "on an EMCY with a fault (or a failed start)")
      ->capture_default_str();
  run->add_option("--epoch-file", a.epoch_file,
                  "authenticated bus: the master's boot count, read, +1 and written before the "
                  "first SYNC (default: the bench's key file + .epoch)")
      ->check(mrm::cli::output_file());
  run->add_option("--stats", a.stats, "write counters, nodes and SYNC timing as JSON on exit")
      ->check(mrm::cli::output_file());
  add_number(run, "--rt-priority", &a.rt_priority, mrm::cli::kRtPriority,
             "SCHED_FIFO priority of the SYNC loop");
  add_number(run, "--cpu", &a.cpu, mrm::cli::kCpu, "pin the SYNC loop to this CPU");
  run->add_flag("--mlockall", a.mlock, "lock all memory");
  add_number(run, "--prefault-kib", &a.prefault_kib, mrm::cli::kPrefaultKib,
             "pre-fault this much stack");
  run->add_flag("--require-rt", a.require_rt, "exit (status 5) if a real-time step fails");
  run->add_flag("--quiet", a.quiet, "no start line and no table at the end");

  StatusArgs s;
  CLI::App* status = app.add_subcommand("status", "Listen and print every node's state.");
  status->add_option("--can", s.iface, "CAN interface")->capture_default_str();
  add_number(status, "--seconds", &s.seconds, mrm::cli::kWaitSeconds,
             "listen this long (heartbeats come every 100 ms)")
      ->capture_default_str();
  status->add_flag("--watch", s.watch, "a live table, redrawn twice a second, until Ctrl-C");
  status->add_flag("--fd", s.fd, "the bus runs CAN FD (bench bus.format fd)");
  add_number(status, "--until-running", &s.until_running, {1, double(kMaxNodes), "nodes"},
             "stop as soon as N nodes are operational, drive enabled, no fault, and print "
             "the table; exit 5 if not within --seconds")
      ->excludes("--watch");

  NmtArgs n;
  CLI::App* nmt = app.add_subcommand("nmt", "Send one NMT command (reset clears a latched fault).");
  nmt->add_option("--can", n.iface, "CAN interface")->capture_default_str();
  mrm::cli::add_choice(nmt, "command", &n.what, {"start", "stop", "preop", "reset"},
                       "the NMT command")
      ->required();
  add_number(nmt, "--node", &n.node, {0, 63, "", false, "0 = all"}, "node id 1..63, 0 = all");
  nmt->add_flag("--fd", n.fd, "send it as a CAN FD frame (bench bus.format fd)");
  IdentifyArgs id;
  CLI::App* identify = add_identify_command(&app, &id);
  app.footer(
      "Exit status: 0 done, 1 --stats not written, 2 bad input, 3 CAN, 4 a node never booted, 5 "
      "real-time setup failed with --require-rt (status: fewer than N nodes running), 6 a policy "
      "halted the arm, 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it.");
  MRM_CLI_PARSE(app, argc, argv);
  if (run->parsed()) return cmd_run(a);
  if (status->parsed()) return cmd_status(s);
  if (identify->parsed()) return cmd_identify(id);
  return cmd_nmt(n);
}
