// SPDX-License-Identifier: Apache-2.0
// An in-process CAN bus for UNIT TESTS ONLY. Not real-time: it takes a mutex and waits on a
// condition variable, which is acceptable in a test and forbidden in the control loop on
// target. Firmware links SocketCanPort there; tests link this to run several "joint
// modules" (threads, or plain calls in one thread) against one bus with no kernel CAN.
//
// Semantics follow SocketCAN's defaults so tests mean what the real bus means:
//  - a frame sent on one port reaches every other attached port, never the sender;
//  - acceptance filters as CanPort::set_filters (default: receive everything, n == 0:
//    receive no data frames); error frames bypass filters, as CAN_RAW_ERR_FILTER does;
//  - each port has a bounded receive queue; a frame arriving at a full queue is dropped
//    and counted in that port's rx_overflow (like a full socket receive buffer).
// Fault injection (drop frames, tx queue full, bus state) lets firmware fault handling be
// tested where vcan cannot help: vcan has no queue, no arbitration and no bus-off.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"

namespace mrm {

struct InprocPortOptions {
  size_t queue_capacity = 64;  // receive queue depth, fixed at attach()
  bool error_frames = true;    // deliver error frames (what SocketCanOptions::error_mask does)
};

class InprocBus {
 public:
  // timestamp_clock stamps RxFrame::timestamp_ns at send time (e.g. a SyncClock for
  // deterministic stamps); nullptr leaves timestamps 0. It must outlive the bus's ports.
  explicit InprocBus(Clock* timestamp_clock = nullptr);
  ~InprocBus();
  InprocBus(const InprocBus&) = delete;
  InprocBus& operator=(const InprocBus&) = delete;

  // A new node on the bus. Ports may outlive the bus object (they share its state).
  std::unique_ptr<CanPort> attach(const InprocPortOptions& options = {});

  // --- Fault injection. `port` is a pointer returned by attach(); nullptr = every port.
  // Each returns false if `port` is not attached to this bus.

  // The next k frames sent by any port are lost on the wire: the sender sees kOk and
  // counts tx_frames, no port receives them.
  void drop_next(size_t k);
  // While set, send() on `port` returns kQueueFull and counts tx_queue_full.
  bool set_tx_queue_full(const CanPort* port, bool full);
  // Puts `port`'s controller into `state`, as a driver would: bus_state() changes at once,
  // the port receives the matching error frame (make_state_error_frame) if it takes error
  // frames, entering bus-off counts bus_off, and while bus-off send() returns kError.
  bool set_bus_state(const CanPort* port, CanBusState state);
  // Delivers `frame` to every port (through its filters) as if another node sent it.
  void inject(const CanFrame& frame);

  uint64_t frames_sent() const;     // frames put on the bus, dropped ones included
  uint64_t frames_dropped() const;  // frames lost through drop_next()

  struct Core;  // shared with the ports; defined in inproc_bus.cc

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace mrm
