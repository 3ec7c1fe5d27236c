// SPDX-License-Identifier: Apache-2.0
// A lock-free in-process CAN link for tests and benchmarks of the real-time
// loop (tests/*/no_alloc, tools/mrm_loop_latency; never in mrm-joint itself): two ports
// joined by two single-producer/single-consumer rings (one per direction).
// Unlike tests/support/inproc_bus.h (mutex + condvar), nothing here locks, allocates or
// makes a system call, so a test can prove that the loop itself does none.
// Exactly one thread per port; a frame sent on A is received on B and back.
#pragma once

#include <thread>

#include "firmware/ports/can_port.h"
#include "firmware/ports/clock.h"
#include "firmware/util/spsc_ring.h"

namespace mrm::runtime {

class SpscCanLink {
 public:
  using Ring = SpscRing<CanFrame, 1024>;

  class Port final : public CanPort {
   public:
    Port(Ring* tx, Ring* rx, Clock* clock) : tx_(tx), rx_(rx), clock_(clock) {}
    // HARD-REAL-TIME: one ring push.
    CanTxResult hrt_send(const CanFrame& f) noexcept override {
      if (!tx_->hrt_push(f)) {
        ++c_.tx_queue_full;
        return CanTxResult::kQueueFull;
      }
      ++c_.tx_frames;
      return CanTxResult::kOk;
    }
    // HARD-REAL-TIME for timeout 0 (one ring pop). A positive timeout spins
    // with yields on the clock (the simulator side of a test only).
    CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override {
      const int64_t until = timeout_ns > 0 ? clock_->hrt_now_ns() + timeout_ns : 0;
      for (;;) {
        if (rx_->hrt_pop(&out->frame)) {
          out->timestamp_ns = 0;
          ++c_.rx_frames;
          return CanRxResult::kFrame;
        }
        if (timeout_ns <= 0 || clock_->hrt_now_ns() >= until) return CanRxResult::kTimeout;
        std::this_thread::yield();
      }
    }
    bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
    CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
    CanCounters counters() const noexcept override { return c_; }

   private:
    Ring* tx_;
    Ring* rx_;
    Clock* clock_;
    CanCounters c_;
  };

  explicit SpscCanLink(Clock* clock) : a_(&ab_, &ba_, clock), b_(&ba_, &ab_, clock) {}
  Port* a() { return &a_; }
  Port* b() { return &b_; }

 private:
  Ring ab_, ba_;
  Port a_, b_;
};

}  // namespace mrm::runtime
