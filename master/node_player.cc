// SPDX-License-Identifier: Apache-2.0
#include "master/node_player.h"

#include "firmware/protocol/codec.h"

namespace mrm::master {

void play_nodes(CanPort* port, const NodePlayerOptions& o, const std::atomic<bool>* stop) {
  CanFrame f;
  for (int n = 1; n <= o.nodes; ++n) {
    encode_heartbeat(static_cast<uint8_t>(n), HeartbeatMsg{NmtState::kPreOperational}, &f);
    port->hrt_send(f);
  }
  uint8_t alive = 0;
  bool silent = false;
  while (!stop->load(std::memory_order_relaxed)) {
    RxFrame rx;
    if (port->hrt_receive(&rx, 1'000'000) != CanRxResult::kFrame) continue;
    const FrameKind k = classify(rx.frame.id);
    SyncMsg sync;
    NmtMsg nmt;
    if (k.type == MessageType::kSync && decode_sync(rx.frame, &sync) == DecodeResult::kOk) {
      silent = o.silent_node != 0 && sync.counter >= o.silent_from;
      alive = static_cast<uint8_t>((alive + 1) & 0xF);
      for (int n = 1; n <= o.nodes; ++n) {
        if (silent && n == o.silent_node) continue;
        CommandMsg c;
        c.cycle = cycle_byte(sync.counter);
        c.alive = alive;
        encode_command(static_cast<uint8_t>(n), c, &f);
        port->hrt_send(f);
      }
    } else if (k.type == MessageType::kNmt && decode_nmt(rx.frame, &nmt) == DecodeResult::kOk &&
               nmt.command == NmtCommand::kStart) {
      for (int n = 1; n <= o.nodes; ++n) {
        if ((nmt.node != 0 && nmt.node != n) || (silent && n == o.silent_node)) continue;
        encode_heartbeat(static_cast<uint8_t>(n), HeartbeatMsg{NmtState::kOperational}, &f);
        port->hrt_send(f);
      }
    }
  }
}

}  // namespace mrm::master
