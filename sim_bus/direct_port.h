// SPDX-License-Identifier: Apache-2.0
// A CanPort that hands every sent frame straight to a receiver function in
// the same thread: how the in-process runner connects a joint module's
// firmware to the simulated amplifier without a bus. No queue, no lock.
#pragma once

#include "firmware/ports/send_only_port.h"

namespace mrm::sim {

template <typename Receiver>
class DirectPort final : public SendOnlyCanPort {
 public:
  explicit DirectPort(Receiver* r) : r_(r) {}
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    ++c_.tx_frames;
    r_->hrt_on_frame(f);
    return CanTxResult::kOk;
  }
  CanCounters counters() const noexcept override { return c_; }

 private:
  Receiver* r_;
  CanCounters c_;
};

}  // namespace mrm::sim
