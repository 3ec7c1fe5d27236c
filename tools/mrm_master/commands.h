// SPDX-License-Identifier: Apache-2.0
// The subcommands of mrm-master, one file each (main.cc only parses the
// command line). Return value: the process exit status (main.cc lists them).
#pragma once

#include <cstddef>
#include <string>

namespace mrm::master {

struct RunArgs {
  std::string iface, config, situation, stats;  // iface "": the bench's buses, else can0
  std::string epoch_file;  // authenticated bus: the boot count (default: key file + ".epoch")
  bool realtime = false, lockstep = true, quiet = false;
  double duration = 0, boot_timeout = 10, node_timeout = 0, start_timeout = 0;
  double sync_period = 0;  // --realtime: wall seconds between SYNCs (0: the bench's period)
  std::string on_lost = "preop-all", on_fault = "preop-all";
  int rt_priority = 0, cpu = -1;
  size_t prefault_kib = 0;
  bool mlock = false, require_rt = false;
};
// Be the arm's master: boot, start, SYNC until the run's cycles or a stop.
int cmd_run(const RunArgs& a);

struct StatusArgs {
  std::string iface = "can0";
  double seconds = 1.5;
  bool watch = false, fd = false;
  // > 0: stop listening as soon as that many nodes run (a script's "is the
  // arm up?", race-free however short the run: each joint's heartbeat
  // announces its NMT change at once), exit 5 if they do not within `seconds`.
  int until_running = 0;
};
// Listen and print every node's state.
int cmd_status(const StatusArgs& a);

struct NmtArgs {
  std::string iface = "can0", what;  // what: start | stop | preop | reset
  int node = 0;                      // 0: every node
  bool fd = false;
};
// Send one NMT command.
int cmd_nmt(const NmtArgs& a);

}  // namespace mrm::master
