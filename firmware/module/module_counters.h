// SPDX-License-Identifier: Apache-2.0
// What a joint module counts, declared once (firmware/util/counter_table.h):
// the fields of ModuleCounters, mrm-joint's JSON stats and printout, and the
// joint's anomaly counters in every run's metrics.json all come from these
// rows. The rows' order is the printout's.
#pragma once

#include <cstdint>

#include "firmware/ports/can_port.h"
#include "firmware/util/counter_table.h"

// The cycles and the frames. X(name, label, kind, meaning)
#define MRM_MODULE_FRAME_COUNTERS(X)                                                     \
  X(cycles, "cycles", kCount, "hrt_run_cycle() calls")                                   \
  X(held_cycles, "held", kAnomaly, "cycles run on held data (no fresh valid sample)")    \
  X(rejected_frames, "rejected", kAnomaly, "invalid frames for this node + unknown ids") \
  X(bad_crc, "crc", kCause, "refused: the E2E CRC")                                      \
  X(bad_length, "len", kCause, "refused: the length")                                    \
  X(stale, "stale", kCause, "refused: the alive counter (repeated, out of sequence)")    \
  X(bad_field, "field", kCause, "refused: a field out of range or a reserved bit set")   \
  X(unknown_id, "unknown", kCause,                                                       \
    "refused: an id of no frame this node takes, or not the bus's format")               \
  X(late, "late", kAnomaly, "valid sensor frames for a cycle that is not open")          \
  X(foreign_frames, "foreign", kAnomaly,                                                 \
    "valid frames on this node's own transmit ids it did not send (a duplicate id)")     \
  X(auth_failed, "auth", kAnomaly,                                                       \
    "authenticated bus: frames refused by their tag, freshness or length")               \
  X(commands_sent, "commands", kCount, "COMMAND frames sent")                            \
  X(tx_failures, "tx_fail", kAnomaly, "CanPort::hrt_send not kOk")                       \
  X(faults, nullptr, kAnomaly, "faults latched")                                         \
  X(bus_off, nullptr, kAnomaly, "the CAN controller went bus-off")

// The SYNC and the joint's own clock.
#define MRM_MODULE_SYNC_COUNTERS(X)                                                         \
  X(syncs, nullptr, kCount, "SYNC frames that opened a cycle")                              \
  X(local_ticks, nullptr, kCount, "real-time mode: cycles opened on the joint's own clock") \
  X(stale_syncs, "stale_syncs", kAnomaly,                                                   \
    "SYNC counter equal to the last one: ignored (no cycle twice)")                         \
  X(sync_restarts, "sync_restarts", kAnomaly,                                               \
    "SYNC counter went back: the master restarted (fault if operational)")                  \
  X(late_syncs, "late_syncs", kAnomaly,                                                     \
    "real-time: SYNC of a cycle already opened on the joint's clock")                       \
  X(missed_periods, "missed_periods", kAnomaly,                                             \
    "real-time: loop periods the driver could not run (overruns)")

#define MRM_MODULE_COUNTERS(X) MRM_MODULE_FRAME_COUNTERS(X) MRM_MODULE_SYNC_COUNTERS(X)

namespace mrm::module {

struct ModuleCounters {
  MRM_MODULE_COUNTERS(MRM_COUNTER_FIELD)
};

inline constexpr CounterInfo kModuleCounterRows[] = {MRM_MODULE_COUNTERS(MRM_COUNTER_ROW)};

// f(const CounterInfo&, uint64_t) for every row, in the table's order; and
// for the rows of each part.
template <typename F>
constexpr void for_each_frame_counter(const ModuleCounters& c, F&& f) {
  MRM_MODULE_FRAME_COUNTERS(MRM_COUNTER_VISIT)
}
template <typename F>
constexpr void for_each_sync_counter(const ModuleCounters& c, F&& f) {
  MRM_MODULE_SYNC_COUNTERS(MRM_COUNTER_VISIT)
}
template <typename F>
constexpr void for_each_counter(const ModuleCounters& c, F&& f) {
  for_each_frame_counter(c, f);
  for_each_sync_counter(c, f);
}

// The counters of a joint process (mrm-joint's stats and printout): the
// module's, with the socket's reported ones (can_port.h) between its frames'
// and its SYNC's. A name both have is the socket's (bus_off: the port sees
// every bus-off, the module those its driver passed on).
template <typename F>
constexpr void for_each_joint_counter(const ModuleCounters& c, const CanCounters& socket, F&& f) {
  const auto module_row = [&f](const CounterInfo& k, uint64_t v) {
    if (!socket_reports(k.name)) f(k, v);
  };
  for_each_frame_counter(c, module_row);
  for_each_counter(socket, [&f](const CounterInfo& k, uint64_t v) {
    if (socket_reports(k.name)) f(k, v);
  });
  for_each_sync_counter(c, module_row);
}

}  // namespace mrm::module
