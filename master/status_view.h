// SPDX-License-Identifier: Apache-2.0
// The status table of an arm's nodes (`mrm-master status`, and the master's
// exit summary): per node its NMT state (heartbeat), drive state, fault and
// counters (STATUS page 0), timing (page 1), frames seen and the last EMCY.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "master/bus_master.h"

namespace mrm::master {

// Nodes 1..max_node that sent anything, and every configured node.
void print_node_table(const BusMaster& m, int64_t now_ns, FILE* out);

// One event as a log line (the master's journal).
std::string describe(const MasterEvent& e);

}  // namespace mrm::master
