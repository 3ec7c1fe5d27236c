// SPDX-License-Identifier: Apache-2.0
// The narrow CAN interface the firmware talks through. Implemented by
// hal/socketcan_port (Linux SocketCAN) and tests/support/inproc_bus (unit tests only);
// one day by a joint MCU's CAN peripheral driver.
//
// HARD-REAL-TIME: every method is called from the control loop. Implementations
// must not allocate, lock, throw or block longer than the timeout given.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/ports/can_frame.h"
#include "firmware/util/counter_table.h"

namespace mrm {

enum class CanTxResult : uint8_t {
  kOk = 0,
  kQueueFull,  // ENOBUFS / EAGAIN: dropped and counted, never waited for
  kError,      // any other failure (bus-off, interface down)
};

enum class CanRxResult : uint8_t {
  kFrame = 0,  // *out holds a frame
  kTimeout,    // nothing arrived before the deadline
  kError,      // the port failed (interface gone); see counters()
};

enum class CanBusState : uint8_t { kErrorActive = 0, kErrorWarning, kErrorPassive, kBusOff };

// A port's counters (firmware/util/counter_table.h). The labelled rows are the
// ones a joint process reports (mrm-joint's stats and printout, in this order).
// X(name, label, kind, meaning)
#define MRM_CAN_COUNTERS(X)                                                                    \
  X(rx_frames, nullptr, kCount, "frames received")                                             \
  X(rx_overflow, "rx_overflow", kAnomaly,                                                      \
    "frames the kernel dropped (SO_RXQ_OVFL) or the in-process queue lost")                    \
  X(tx_frames, nullptr, kCount, "frames sent")                                                 \
  X(tx_queue_full, "tx_queue_full", kAnomaly, "ENOBUFS / EAGAIN on send")                      \
  X(tx_errors, "tx_errors", kAnomaly, "sends that failed otherwise (bus-off, interface down)") \
  X(error_frames, nullptr, kCount, "error frames received")                                    \
  X(bus_off, "bus_off", kAnomaly, "bus-off events")

struct CanCounters {
  MRM_CAN_COUNTERS(MRM_COUNTER_FIELD)
};

inline constexpr CounterInfo kCanCounterRows[] = {MRM_CAN_COUNTERS(MRM_COUNTER_ROW)};

template <typename F>
constexpr void for_each_counter(const CanCounters& c, F&& f) {
  MRM_CAN_COUNTERS(MRM_COUNTER_VISIT)
}

// Whether a port's reported rows (those with a label) have this name.
constexpr bool socket_reports(const char* name) noexcept {
  for (const CounterInfo& k : kCanCounterRows) {
    if (k.label != nullptr && same_counter_name(k.name, name)) return true;
  }
  return false;
}

// Acceptance filter: a frame passes when (frame.id & mask) == (id & mask).
struct CanFilter {
  uint32_t id = 0;
  uint32_t mask = 0;
  bool extended = false;
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  // HARD-REAL-TIME. Never blocks: a full queue returns kQueueFull.
  virtual CanTxResult hrt_send(const CanFrame& frame) noexcept = 0;
  // HARD-REAL-TIME. Waits at most timeout_ns (0 = poll) for one frame.
  virtual CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept = 0;
  // HARD-REAL-TIME. Waits at most timeout_ns (0 = poll) for the first frame, then takes
  // what else is queued without waiting, up to max frames into out[0..*n). kFrame with
  // *n >= 1, or kTimeout / kError with *n = 0. A port that can read a batch in one call
  // (SocketCAN: recvmmsg) overrides it; this default is hrt_receive() in a loop.
  virtual CanRxResult hrt_receive_burst(RxFrame* out, size_t max, size_t* n,
                                        int64_t timeout_ns) noexcept {
    *n = 0;
    if (max == 0) return CanRxResult::kError;
    CanRxResult r = hrt_receive(&out[0], timeout_ns);
    if (r != CanRxResult::kFrame) return r;
    for (*n = 1; *n < max && hrt_receive(&out[*n], 0) == CanRxResult::kFrame; ++*n) {
    }
    return CanRxResult::kFrame;
  }
  // Setup time: replaces the acceptance filters (n == 0: receive nothing).
  virtual bool set_filters(const CanFilter* filters, size_t n) noexcept = 0;
  virtual CanBusState hrt_bus_state() const noexcept = 0;
  virtual CanCounters counters() const noexcept = 0;
};

}  // namespace mrm
