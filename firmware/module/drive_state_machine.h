// SPDX-License-Identifier: Apache-2.0
// The joint's NMT state (CiA 301) and drive state (CiA 402-like), with the
// latched fault, as one small state machine. Every transition is a method;
// nothing else writes the three states. The joint module decides when to call
// them (frames, cycles, supervision) and sends what they announce (heartbeat,
// EMCY). Each transition is tested in tests/firmware/module/state_machines_test.cc.
//
//   boot() ------------------> BootUp
//   enter_pre_operational() -> PreOperational / ReadyToSwitchOn, fault cleared
//   start()    PreOperational|Stopped, no fault -> Operational / OperationEnabled
//   enter_identification()  PreOperational, no fault -> Operational / Identification
//   stop()     no fault                         -> Stopped / SwitchOnDisabled
//   latch(f)   no fault yet -> fault f, drive Fault (the first cause stays)
//   fault_output(damping)   while a fault is latched: FaultReaction when the
//                           damping fallback drives the amplifier, else Fault
//   reset()    any -> BootUp (then enter_pre_operational(); clears the fault)
//
// HARD-REAL-TIME: every method (no heap, no locks, no I/O).
#pragma once

#include "firmware/protocol/enums.h"

namespace mrm::module {

class DriveStateMachine {
 public:
  NmtState nmt() const noexcept { return nmt_; }
  DriveState drive() const noexcept { return drive_; }
  FaultCode fault() const noexcept { return fault_; }
  bool operational() const noexcept { return nmt_ == NmtState::kOperational; }
  bool faulted() const noexcept { return fault_ != FaultCode::kNone; }
  // A new fault may latch now: operating and none latched yet.
  bool may_latch() const noexcept { return operational() && !faulted(); }
  // An NMT start is accepted in this state (the module may still wait for
  // its first valid sample before calling start()).
  bool may_start() const noexcept {
    return (nmt_ == NmtState::kPreOperational || nmt_ == NmtState::kStopped) && !faulted();
  }

  void boot() noexcept { nmt_ = NmtState::kBootUp; }
  void enter_pre_operational() noexcept {
    nmt_ = NmtState::kPreOperational;
    drive_ = DriveState::kReadyToSwitchOn;
    fault_ = FaultCode::kNone;
  }
  // Returns false (and changes nothing) when a start is not accepted.
  bool start() noexcept {
    if (!may_start()) return false;
    nmt_ = NmtState::kOperational;
    drive_ = DriveState::kOperationEnabled;
    return true;
  }
  bool identifying() const noexcept { return drive_ == DriveState::kIdentification; }
  // Returns false (and changes nothing) outside pre-operational or faulted.
  bool enter_identification() noexcept {
    if (nmt_ != NmtState::kPreOperational || faulted()) return false;
    nmt_ = NmtState::kOperational;
    drive_ = DriveState::kIdentification;
    return true;
  }
  bool stop() noexcept {
    if (faulted()) return false;
    nmt_ = NmtState::kStopped;
    drive_ = DriveState::kSwitchOnDisabled;
    return true;
  }
  // Returns false when a fault is latched already (the first cause stays).
  bool latch(FaultCode f) noexcept {
    if (faulted() || f == FaultCode::kNone) return false;
    fault_ = f;
    drive_ = DriveState::kFault;
    return true;
  }
  void fault_output(bool damping) noexcept {
    if (faulted()) drive_ = damping ? DriveState::kFaultReaction : DriveState::kFault;
  }
  void reset() noexcept { nmt_ = NmtState::kBootUp; }

 private:
  NmtState nmt_ = NmtState::kBootUp;
  DriveState drive_ = DriveState::kNotReady;
  FaultCode fault_ = FaultCode::kNone;
};

}  // namespace mrm::module
