// SPDX-License-Identifier: Apache-2.0
// A CanPort that records what the module sends, for in-process tests of the
// joint module's state machine. Test-only (std::vector).
#pragma once

#include <vector>

#include "firmware/ports/send_only_port.h"
#include "firmware/protocol/codec.h"

namespace mrm::test {

class CapturePort final : public SendOnlyCanPort {
 public:
  CanTxResult hrt_send(const CanFrame& f) noexcept override {
    frames.push_back(f);
    return CanTxResult::kOk;
  }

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
