// SPDX-License-Identifier: Apache-2.0
// `mrm-master run --stats FILE`: the run's counters, every node's state and,
// in real time, the SYNC loop's timing, as JSON (tools/mrm_lab reads it).
#pragma once

#include <string>

#include "master/bus_master.h"
#include "master/master_loops.h"

namespace mrm::master {

// end: "done", "stopped" or "boot_timeout". False when the file cannot be written.
bool write_stats(const std::string& path, const BusMaster& m, const MasterStats& s,
                 const LoopOptions& lo, bool realtime, const char* end);

}  // namespace mrm::master
