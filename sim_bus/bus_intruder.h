// SPDX-License-Identifier: Apache-2.0
// A node of the in-process bench that is not the bench's: it hears every
// frame the others put on the bus and sends its own, delivered to every
// node as a bus would (the fault matrix's attackers, in one process:
// tests/sim_bus/intruder_test.cc). RunSpec::intruder; none by default.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/ports/can_frame.h"
#include "firmware/protocol/codec.h"

namespace mrm::sim {

class BusIntruder {
 public:
  virtual ~BusIntruder() = default;
  // Every frame a node sent: SYNC, NMT, SENSOR, MOTOR, COMMAND, STATUS, EMCY...
  virtual void hear(const CanFrame& f) = 0;
  // Its frames of this cycle, sent after the SYNC (before the samples).
  virtual void act(uint32_t cycle, std::vector<CanFrame>* out) = 0;
};

// The joints' frames on their way to the amplifiers, heard by the intruder.
template <typename Receiver>
class TapLink {
 public:
  TapLink(Receiver* r, BusIntruder* intruder) : r_(r), intruder_(intruder) {}
  void hrt_on_frame(const CanFrame& f) noexcept {
    if (intruder_ != nullptr) intruder_->hear(f);
    r_->hrt_on_frame(f);
  }

 private:
  Receiver* r_;
  BusIntruder* intruder_;
};

}  // namespace mrm::sim
