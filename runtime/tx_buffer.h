// SPDX-License-Identifier: Apache-2.0
// A CanPort that only queues: the joint module "sends" into it while the loop
// computes, and the loop's write stage flushes the queue to the bus. So every
// frame of a cycle leaves in one place, and the stages can be timed apart.
// Fixed capacity, no allocation; a frame beyond it is dropped and counted
// (a cycle sends at most COMMAND, STATUS, heartbeat and EMCY: 4; the read
// stage flushes early when a backlog of SYNCs closes several cycles).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/ports/send_only_port.h"

namespace mrm::runtime {

class TxBuffer final : public SendOnlyCanPort {
 public:
  static constexpr size_t kCapacity = 32;

  // HARD-REAL-TIME. Queues the frame; kQueueFull when the buffer is full.
  CanTxResult hrt_send(const CanFrame& frame) noexcept override {
    if (n_ >= kCapacity) {
      ++overflow_;
      return CanTxResult::kQueueFull;
    }
    frames_[n_++] = frame;
    return CanTxResult::kOk;
  }

  // HARD-REAL-TIME. Sends every queued frame on `bus` in order; returns how
  // many the bus refused (queue full or error: dropped, never waited for).
  size_t hrt_flush(CanPort* bus) noexcept {
    size_t failed = 0;
    for (size_t i = 0; i < n_; ++i) {
      if (bus->hrt_send(frames_[i]) != CanTxResult::kOk) ++failed;
    }
    n_ = 0;
    return failed;
  }
  size_t pending() const noexcept { return n_; }
  uint64_t overflow() const noexcept { return overflow_; }

 private:
  CanFrame frames_[kCapacity];
  size_t n_ = 0;
  uint64_t overflow_ = 0;
};

}  // namespace mrm::runtime
