// SPDX-License-Identifier: Apache-2.0
// The joints' side of the bus for a master's loop run without joints (the
// no-allocation test, mrm-loop-latency): what a JointModule answers, and no
// more. Runs on its own thread until *stop.
#pragma once

#include <atomic>
#include <cstdint>

#include "firmware/ports/can_port.h"

namespace mrm::master {

struct NodePlayerOptions {
  int nodes = 2;             // node ids 1..nodes
  int silent_node = 0;       // this node falls silent (0: none) ...
  uint32_t silent_from = 0;  // ... from this SYNC counter on
};

// A boot-up heartbeat per node, then each node's COMMAND for every SYNC and
// an operational heartbeat from each node an NMT start addresses.
void play_nodes(CanPort* port, const NodePlayerOptions& o, const std::atomic<bool>* stop);

}  // namespace mrm::master
