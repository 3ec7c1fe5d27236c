// SPDX-License-Identifier: Apache-2.0
// The two clocks of mrm-master's SYNC:
//   hrt_run_lockstep_master  SYNC k+1 once every (not lost) node's COMMAND for k
//       is on the bus, or lockstep_timeout_ns has passed (counted): the
//       cycle's COMMAND frames pace the bus, so a run with mrm-sim (which
//       then plays only the modules) equals the in-process run bit for bit.
//       The NMT start sequence runs between cycle 0's COMMANDs and SYNC 1,
//       the moment the in-process runner starts its joints.
//   hrt_run_realtime_master  SYNC on a fixed-rate loop (absolute deadlines,
//       overrun skip-ahead, wake-up latency histogram), whatever the nodes
//       do: a silent node never holds the arm's clock.
// Both first wait (boot_timeout_ns) for every node's heartbeat, stop after
// `cycles` SYNCs (0: until *stop) and leave every node pre-operational.
//
// HARD-REAL-TIME: the cycle loop of both allocates nothing, takes no lock and
// does no I/O but the CAN port (events leave through the master's ring).
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"
#include "master/bus_master.h"
#include "master/master_counters.h"
#include "runtime/loop_stats.h"

namespace mrm::master {

struct LoopOptions {
  int64_t period_ns = 1'000'000;
  int64_t boot_timeout_ns = 10'000'000'000;
  int64_t lockstep_timeout_ns = 2'000'000'000;
  uint64_t cycles = 0;      // 0: until *stop
  uint32_t max_drain = 64;  // frames read per real-time period at most
};

enum class LoopEnd : uint8_t { kDone, kStopped, kBootTimeout };

// The loops' counts (master_counters.h). nmt_tx_failures is the BusMaster's
// (it sends the NMT): the program copies it in before it reports, after its
// last NMT (every node pre-operational once the loop has returned).
struct MasterStats {
  MRM_MASTER_COUNTERS(MRM_COUNTER_FIELD)
  runtime::LoopStats loop;  // real-time: wake-up latency of each SYNC, overruns
};

template <typename F>
constexpr void for_each_counter(const MasterStats& c, F&& f){MRM_MASTER_COUNTERS(MRM_COUNTER_VISIT)}

LoopEnd hrt_run_lockstep_master(BusMaster* m, CanPort* port, Clock* clock, const LoopOptions& o,
                                const std::atomic<bool>* stop, MasterStats* stats) noexcept;
LoopEnd hrt_run_realtime_master(BusMaster* m, CanPort* port, Clock* clock, const LoopOptions& o,
                                const std::atomic<bool>* stop, MasterStats* stats) noexcept;

}  // namespace mrm::master
