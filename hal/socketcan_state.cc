// SPDX-License-Identifier: Apache-2.0
// What SocketCanPort tells any thread: the bus state its error frames give,
// and its counters (lock-free atomics).
#include "hal/socketcan_port.h"

#include "hal/can_error.h"

namespace mrm {

// HARD-REAL-TIME: a few atomic operations.
void SocketCanPort::on_error_frame(const CanFrame& frame) noexcept {
  error_frames_.fetch_add(1, std::memory_order_relaxed);
  const auto old_state = static_cast<CanBusState>(bus_state_.load(std::memory_order_relaxed));
  const CanBusState state = decode_error_frame_state(frame, old_state);
  if (state == CanBusState::kBusOff && old_state != CanBusState::kBusOff) {
    bus_off_.fetch_add(1, std::memory_order_relaxed);
  }
  bus_state_.store(static_cast<uint8_t>(state), std::memory_order_relaxed);
}

// HARD-REAL-TIME: one atomic load.
CanBusState SocketCanPort::hrt_bus_state() const noexcept {
  return static_cast<CanBusState>(bus_state_.load(std::memory_order_relaxed));
}

// HARD-REAL-TIME: atomic loads.
CanCounters SocketCanPort::counters() const noexcept {
  CanCounters c;
  c.tx_frames = tx_frames_.load(std::memory_order_relaxed);
  c.tx_queue_full = tx_queue_full_.load(std::memory_order_relaxed);
  c.tx_errors = tx_errors_.load(std::memory_order_relaxed);
  c.rx_frames = rx_frames_.load(std::memory_order_relaxed);
  c.rx_overflow = rx_overflow_.load(std::memory_order_relaxed);
  c.error_frames = error_frames_.load(std::memory_order_relaxed);
  c.bus_off = bus_off_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace mrm
