// SPDX-License-Identifier: Apache-2.0
// What the bus master counts, declared once (firmware/util/counter_table.h):
// the fields of MasterStats (master_loops.h), mrm-master's JSON stats, and the
// "master" anomaly counters of every run's metrics.json (an in-process run is
// its own master: they are 0 there). mrm-master prints a sentence of its
// own, not these rows: no labels.
#pragma once

#include "firmware/util/counter_table.h"

// X(name, label, kind, meaning)
#define MRM_MASTER_COUNTERS(X)                                                              \
  X(syncs, nullptr, kCount, "SYNC frames sent")                                             \
  X(sync_tx_failures, nullptr, kAnomaly, "SYNC frames the bus did not take")                \
  X(nmt_tx_failures, nullptr, kAnomaly, "NMT frames the bus did not take (BusMaster's)")    \
  X(lockstep_timeouts, nullptr, kAnomaly, "lock-step: cycles closed without every COMMAND") \
  X(frames, nullptr, kCount, "frames received")                                             \
  X(rx_errors, nullptr, kCount, "receives that failed (CanRxResult::kError)")

namespace mrm::master {

inline constexpr CounterInfo kMasterCounterRows[] = {MRM_MASTER_COUNTERS(MRM_COUNTER_ROW)};

}  // namespace mrm::master
