// SPDX-License-Identifier: Apache-2.0
// Several CAN buses of one arm as one CanPort, for the programs that talk to
// every bus (mrm-master, mrm-sim --modules-only; bench file bus.buses):
//   send     a frame of a node (SENSOR, COMMAND, STATUS, EMCY, heartbeat of
//            node N) goes out on N's bus; a frame of the whole arm (NMT,
//            SYNC) on every bus, back to back, so that every bus's SYNC k
//            comes from the same tick of the master's one clock (a bus whose
//            queue was full is owed the frame: the caller's retry of the
//            same frame goes to it alone);
//   receive  a node's frame as it comes, from any bus; a frame of the whole
//            arm once, when it has come on every bus (the master sent it on
//            each): a module that answers SYNC k on bus 2 cannot answer
//            before the joints on bus 2 have seen that SYNC. Should the buses
//            disagree (not the same frame at the head of each), bus 0's is
//            taken and the disagreement counted.
// The ports stay owned by the caller.
//
// HARD-REAL-TIME: send() and receive() allocate nothing and take no lock;
// receive() waits in one ppoll over the buses' sockets.
#pragma once

#include <cstdint>

#include "firmware/ports/can_port.h"

namespace mrm {

class MultiCanPort final : public CanPort {
 public:
  static constexpr int kMaxBuses = 8;
  static constexpr int kMaxNode = 63;

  // ports[0..n) with their sockets fds[0..n) (SocketCanPort::fd()); node_bus[id]
  // is the bus of node id 1..63 (-1: on none; its frames go nowhere).
  MultiCanPort(CanPort* const* ports, const int* fds, int n, const int8_t* node_bus) noexcept;

  CanTxResult hrt_send(const CanFrame& frame) noexcept override;
  CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override;
  bool set_filters(const CanFilter* filters, size_t n) noexcept override;  // on every bus
  CanBusState hrt_bus_state() const noexcept override;                     // the worst
  CanCounters counters() const noexcept override;                          // the sum

  int buses() const noexcept { return n_; }
  // Frames of the whole arm whose copies differed between the buses.
  uint64_t broadcast_mismatches() const noexcept { return mismatches_; }
  // Frames of the whole arm dropped because one bus ran kHold ahead of another.
  uint64_t broadcast_overflows() const noexcept { return overflows_; }

 private:
  static constexpr int kHold = 16;  // frames of the whole arm one bus may be ahead
  struct Held {
    CanFrame f[kHold];
    int64_t t[kHold];
    int head = 0, size = 0;
  };
  // A frame of the whole arm came on bus i: true with *out when every bus has it.
  bool hold(int i, const RxFrame& rx, RxFrame* out) noexcept;

  CanPort* ports_[kMaxBuses] = {};
  int fds_[kMaxBuses] = {};
  int n_ = 0;
  int8_t node_bus_[kMaxNode + 1] = {};
  Held held_[kMaxBuses];
  int next_ = 0;         // round robin: the bus read first
  CanFrame owed_frame_;  // a frame of the whole arm some bus's full queue refused
  uint32_t owed_ = 0;    // the buses that still owe it (bit i: bus i)
  uint64_t mismatches_ = 0, overflows_ = 0;
};

}  // namespace mrm
