// SPDX-License-Identifier: Apache-2.0
// mrm-sim --modules-only: the simulated modules (sensor boards and
// amplifiers) without the master's role. The arm's clock is someone else's
// SYNC (mrm-master, in lock-step or real time): on SYNC c the sensor boards
// send cycle c's samples; a cycle closes (the amplifiers apply the commands
// for one period, the plant advances) when every joint's command for it is
// in, or at the next SYNC with what came (a missed command, counted). So
// the plant advances one period per SYNC, at the master's pace.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"
#include "sim_bus/csv_writer.h"
#include "sim_bus/metrics.h"
#include "sim_bus/sim_endpoint.h"
#include "sim_bus/simulated_modules.h"

namespace mrm::sim {

struct ModulesRun {
  uint64_t cycles = 0;          // closed
  uint64_t syncs = 0;           // SYNC frames taken
  uint64_t closed_on_sync = 0;  // cycles the next SYNC closed (a command missing)
  uint64_t repeated_syncs = 0;  // SYNCs with the last one's counter (a duplicate): ignored
  uint64_t lost_syncs = 0;      // counters skipped (SYNCs lost): run without commands
  uint64_t tx_fail = 0;
  bool master_silent = false;  // no SYNC in time: the run ended early
  // The master ended (MasterWait::master_ended) before the run's last cycle
  // closed: its last SYNC or a last COMMAND was lost on the bus.
  bool master_ended = false;
  uint32_t last_counter = 0;   // the newest SYNC counter taken
  uint64_t closed_at_end = 0;  // the open cycle, closed without a command
  uint64_t lost_at_end =
      0;  // the master's last SYNCs never taken (in lost_syncs too): run without commands
};

// How long the modules wait for the master's SYNC before they end the run.
struct MasterWait {
  // Until the first SYNC: the master's start-up (mrm-lab starts every joint
  // and then the master after the modules said they are ready; 12 joint
  // processes in a loaded UML took 36 s, campaign of 2026-12-18).
  int64_t first_ns;
  int64_t between_ns;  // after it: the master is gone
  // Set when the master's process has ended after its cycles (mrm-lab saw it
  // exit 0, and signals mrm-sim): its every SYNC is on the bus, so what is
  // queued is taken, the open cycle closed with what came, the SYNCs never
  // taken run without commands, and the run ends then, not `between_ns`
  // later. Null: only the wait.
  const std::atomic<bool>* master_ended = nullptr;
};

// The cycle loop: runs until `cycles` cycles are closed, *stop, or no SYNC in
// time (wait). *closed (null: none) follows the cycles closed, for a progress
// display on another thread.
// HARD-REAL-TIME once set up: metrics->reserve(cycles) first (hrt_add keeps
// records within the reserved room only) and csv opened.
ModulesRun hrt_run_modules_only(CanPort* port, Clock* clock, SimulatedModules* plant,
                                SimEndpoint* endpoint, MetricsAccumulator* metrics, CsvWriter* csv,
                                uint64_t cycles, MasterWait wait, const std::atomic<bool>* stop,
                                std::atomic<uint64_t>* closed) noexcept;

// mrm-sim's run: the cycle loop on this thread and, when `progress`, the
// simulated time on stderr from another one (a line from the loop's own
// thread would be I/O on the period).
ModulesRun run_modules_only(CanPort* port, Clock* clock, SimulatedModules* plant,
                            SimEndpoint* endpoint, MetricsAccumulator* metrics, CsvWriter* csv,
                            uint64_t cycles, MasterWait wait, const std::atomic<bool>* stop,
                            bool progress);

}  // namespace mrm::sim
