// SPDX-License-Identifier: Apache-2.0
// The ranges several programs' flags share, each declared once; a flag of one
// program declares its range beside itself (args.h: cli::Range).
#pragma once

#include "cli/args.h"

namespace mrm::cli {

// A CAN node id (CiA 301: 1..127; this bus's joints: 1..63, wire_table.h).
inline const Range kNodeId{1, 63, "", false, "the bus's node ids"};
// SCHED_FIFO priorities (sched_get_priority_max(SCHED_FIFO) on Linux: 99).
inline const Range kRtPriority{1, 99, ""};
// A CPU index (CPU_SETSIZE on Linux: 1024).
inline const Range kCpu{0, 1023, ""};
// Stack to pre-fault: at most 1 GiB (hal/rt_setup checks the thread's stack).
inline const Range kPrefaultKib{0, 1 << 20, "KiB"};
// A simulated run: every cycle's record is kept in memory for the metrics
// (and written to the CSV), ~60 bytes a joint a cycle: an hour of a 12-joint
// arm at 1 kHz is 2.6 GB.
inline const Range kRunSeconds{0, 3600, "s", true, "every cycle is kept in memory"};
// A wait for a peer (heartbeats, a SYNC, a boot): longer is a hang, not a wait.
inline const Range kWaitSeconds{0, 3600, "s", true};
// A bus's nominal bit rate (ISO 11898: up to 1 Mbit/s) and an FD data phase
// (up to 8 Mbit/s with today's transceivers; 20 allowed for the future).
inline const Range kBitRate{10e3, 1e6, "bit/s"};
inline const Range kFdDataBitRate{10e3, 20e6, "bit/s"};

}  // namespace mrm::cli
