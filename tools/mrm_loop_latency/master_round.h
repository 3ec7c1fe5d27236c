// SPDX-License-Identifier: Apache-2.0
// tools/loop-latency --master: one round of mrm-master's real-time SYNC loop
// (master/master_loops.h) on a lock-free in-process link, set up as
// `mrm-master run --realtime --rt-priority P --cpu C --mlockall` sets it up;
// a thread on another CPU plays the arm's joints (boot-up heartbeats, a
// COMMAND for every SYNC, an operational heartbeat on NMT start).
#pragma once

#include <cstdint>
#include <string>

#include "runtime/loop_stats.h"

namespace mrm::latency {

struct MasterRound {
  runtime::LoopStats loop;  // wake-up latency of every SYNC, overruns
  uint64_t syncs = 0;
  uint64_t commands = 0;     // answers the master saw
  bool operational = false;  // the arm got started
  std::string rt_message;    // a failed real-time step
};

MasterRound run_master_round(int seconds, int period_us, int priority, int cpu, int player_cpu,
                             int nodes);

}  // namespace mrm::latency
