// SPDX-License-Identifier: Apache-2.0
// The frames a joint module sends the master, for the master's tests.
#pragma once

#include "firmware/protocol/codec.h"

namespace mrm::master::test_frames {

inline CanFrame heartbeat(uint8_t node, NmtState s) {
  CanFrame f;
  encode_heartbeat(node, HeartbeatMsg{s}, &f);
  return f;
}
// Node's COMMAND answering SYNC `cycle` (torque off).
inline CanFrame command(uint8_t node, uint32_t cycle) {
  CanFrame f;
  CommandMsg m;
  m.cycle = cycle_byte(cycle);
  m.alive = static_cast<uint8_t>(cycle & 0xF);
  encode_command(node, m, &f);
  return f;
}

}  // namespace mrm::master::test_frames
