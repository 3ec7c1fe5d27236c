// SPDX-License-Identifier: Apache-2.0
// A CanPort the joint module only sends through: the module hears its frames
// from its driver (hrt_handle_frame), never from the port. Subclasses implement
// send(); the rest answers "nothing received, nothing filtered, error
// active, no counters". Used by the transmit buffer of the real-time loop, the
// in-process runner, resim/synth and the tests' capture port.
//
// HARD-REAL-TIME: as CanPort.
#pragma once

#include "firmware/ports/can_port.h"

namespace mrm {

class SendOnlyCanPort : public CanPort {
 public:
  CanRxResult hrt_receive(RxFrame*, int64_t) noexcept override { return CanRxResult::kTimeout; }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState hrt_bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }
};

}  // namespace mrm
