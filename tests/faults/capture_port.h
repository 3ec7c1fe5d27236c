// A CanPort that records what the module sends, for in-process tests of the
// joint module's state machine. Test-only (std::vector).
#pragma once

#include <vector>

#include "firmware/ports/can_port.h"
#include "firmware/protocol/codec.h"

namespace mrm::test {

class CapturePort final : public CanPort {
 public:
  CanTxResult send(const CanFrame& f) noexcept override {
    frames.push_back(f);
    return CanTxResult::kOk;
  }
  CanRxResult receive(RxFrame*, int64_t) noexcept override { return CanRxResult::kTimeout; }
  bool set_filters(const CanFilter*, size_t) noexcept override { return true; }
  CanBusState bus_state() const noexcept override { return CanBusState::kErrorActive; }
  CanCounters counters() const noexcept override { return {}; }

  std::vector<CanFrame> of(MessageType t) const {
    std::vector<CanFrame> out;
    for (const CanFrame& f : frames) {
      if (classify(f.id).type == t) out.push_back(f);
    }
    return out;
  }
  void clear() { frames.clear(); }
  std::vector<CanFrame> frames;
};

}  // namespace mrm::test
