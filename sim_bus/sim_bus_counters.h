// SPDX-License-Identifier: Apache-2.0
// What mrm-sim counts of its bus beside the amplifiers' view
// (sim_endpoint.h), declared once (firmware/util/counter_table.h): its stats
// and printout, and the "sim" anomaly counters of every run's metrics.json
// (an in-process run has no bus: they are 0 there).
#pragma once

#include <cstdint>

#include "firmware/util/counter_table.h"
#include "sim_bus/sim_endpoint.h"

// X(name, label, kind, meaning)
#define MRM_SIM_BUS_COUNTERS(X)                                                       \
  X(lockstep_timeouts, "lockstep_timeouts", kAnomaly,                                 \
    "lock-step: cycles closed at lockstep_timeout_s without every joint's command")   \
  X(realtime_overruns, "realtime_overruns", kCount,                                   \
    "real time: periods skipped to catch up with the wall clock")                     \
  X(tx_fail, "tx_fail", kAnomaly, "SYNC, SENSOR or NMT frames the bus did not take")  \
  X(rx_overflow, "rx_overflow", kAnomaly, "the socket's: frames the kernel dropped")  \
  X(bus_off, "bus_off", kCount, "the socket's bus-off events")                        \
  X(repeated_syncs, nullptr, kAnomaly,                                                \
    "--modules-only: SYNCs with the last one's counter (a duplicate): ignored")       \
  X(lost_syncs, nullptr, kAnomaly, "--modules-only: counters skipped (SYNCs lost)")   \
  X(sync_mismatches, nullptr, kAnomaly,                                               \
    "several buses: SYNC / NMT copies that differed between them (multi_can_port.h)") \
  X(sync_overflows, nullptr, kAnomaly,                                                \
    "several buses: copies one bus ran too far ahead to hold (multi_can_port.h)")

namespace mrm::sim {

struct SimBusCounters {
  MRM_SIM_BUS_COUNTERS(MRM_COUNTER_FIELD)
};

template <typename F>
constexpr void for_each_counter(const SimBusCounters& c, F&& f) {
  MRM_SIM_BUS_COUNTERS(MRM_COUNTER_VISIT)
}

// The counters of the mrm-sim process (its stats and printout): the
// amplifiers', then the bus's.
template <typename F>
constexpr void for_each_sim_counter(const EndpointCounters& e, const SimBusCounters& b, F&& f) {
  for_each_counter(e, f);
  for_each_counter(b, f);
}

}  // namespace mrm::sim
