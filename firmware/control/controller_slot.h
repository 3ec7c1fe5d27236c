// SPDX-License-Identifier: Apache-2.0
// Holds one joint's controller of any kind without the heap: storage for each
// kind lives inside, one is active. Lets the firmware pick the law at start-up
// on an MCU where there is no operator new.
#pragma once

#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"

namespace mrm::control {

class ControllerSlot {
 public:
  ControllerSlot(const JointControlParams& p, ControllerKind kind) noexcept
      : adrc_(p), sgn_(p, false), sat_(p, true), kind_(kind) {}
  JointController& get() noexcept {
    switch (kind_) {
      case ControllerKind::kBaselineSgn:
        return sgn_;
      case ControllerKind::kBaselineSat:
        return sat_;
      case ControllerKind::kAdrc:
        break;
    }
    return adrc_;
  }
  ControllerKind kind() const noexcept { return kind_; }

 private:
  AdrcController adrc_;
  BaselineController sgn_;
  BaselineController sat_;
  ControllerKind kind_;
};

}  // namespace mrm::control
