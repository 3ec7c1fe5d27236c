// SPDX-License-Identifier: Apache-2.0
// The joint's two small state machines, one transition at a time: the NMT /
// drive state with its latched fault (firmware/module/drive_state_machine.h)
// and the sensor supervision (firmware/module/sensor_supervision.h). The
// module-level behaviour they make up is tested in joint_module_test.cc.
#include <gtest/gtest.h>

#include "firmware/module/drive_state_machine.h"
#include "firmware/module/sensor_supervision.h"

namespace mrm::module {
namespace {

DriveStateMachine PreOperational() {
  DriveStateMachine m;
  m.boot();
  m.enter_pre_operational();
  return m;
}

DriveStateMachine Operational() {
  DriveStateMachine m = PreOperational();
  EXPECT_TRUE(m.start());
  return m;
}

TEST(DriveStateMachine, StartsInBootUpNotReady) {
  DriveStateMachine m;
  EXPECT_EQ(m.nmt(), NmtState::kBootUp);
  EXPECT_EQ(m.drive(), DriveState::kNotReady);
  EXPECT_EQ(m.fault(), FaultCode::kNone);
  EXPECT_FALSE(m.may_start());  // boot-up: not before pre-operational
  EXPECT_FALSE(m.start());
  EXPECT_EQ(m.nmt(), NmtState::kBootUp);
}

TEST(DriveStateMachine, PreOperationalIsReadyWithTheAmplifierOff) {
  DriveStateMachine m = PreOperational();
  EXPECT_EQ(m.nmt(), NmtState::kPreOperational);
  EXPECT_EQ(m.drive(), DriveState::kReadyToSwitchOn);
  EXPECT_TRUE(m.may_start());
  EXPECT_FALSE(m.may_latch());  // not operating: supervision and limits do not latch
  // A fault the sensor board reports latches in any state (the module's call).
  EXPECT_TRUE(m.latch(FaultCode::kEncoderFault));
  EXPECT_EQ(m.drive(), DriveState::kFault);
  EXPECT_FALSE(m.may_start());
}

TEST(DriveStateMachine, StartFromPreOperationalOrStopped) {
  DriveStateMachine m = Operational();
  EXPECT_EQ(m.nmt(), NmtState::kOperational);
  EXPECT_EQ(m.drive(), DriveState::kOperationEnabled);
  EXPECT_TRUE(m.may_latch());
  EXPECT_FALSE(m.may_start());  // operational already
  EXPECT_FALSE(m.start());
  ASSERT_TRUE(m.stop());
  EXPECT_EQ(m.nmt(), NmtState::kStopped);
  EXPECT_EQ(m.drive(), DriveState::kSwitchOnDisabled);
  EXPECT_TRUE(m.start());
  EXPECT_EQ(m.nmt(), NmtState::kOperational);
}

TEST(DriveStateMachine, TheFirstFaultLatchesAndStays) {
  DriveStateMachine m = Operational();
  ASSERT_TRUE(m.latch(FaultCode::kSensorTimeout));
  EXPECT_EQ(m.fault(), FaultCode::kSensorTimeout);
  EXPECT_EQ(m.drive(), DriveState::kFault);
  EXPECT_EQ(m.nmt(), NmtState::kOperational);  // NMT stays; the drive is in fault
  EXPECT_FALSE(m.may_latch());
  EXPECT_FALSE(m.latch(FaultCode::kPositionLimit));
  EXPECT_EQ(m.fault(), FaultCode::kSensorTimeout);
  EXPECT_FALSE(m.latch(FaultCode::kNone));
}

TEST(DriveStateMachine, AFaultRefusesStopStartAndLeavesOnlyByReset) {
  DriveStateMachine m = Operational();
  ASSERT_TRUE(m.latch(FaultCode::kBusOff));
  EXPECT_FALSE(m.stop());
  EXPECT_EQ(m.nmt(), NmtState::kOperational);
  EXPECT_FALSE(m.may_start());
  EXPECT_FALSE(m.start());
  m.reset();
  EXPECT_EQ(m.nmt(), NmtState::kBootUp);
  EXPECT_EQ(m.fault(), FaultCode::kBusOff);  // cleared by pre-operational, after the boot-up
  m.enter_pre_operational();
  EXPECT_EQ(m.fault(), FaultCode::kNone);
  EXPECT_EQ(m.drive(), DriveState::kReadyToSwitchOn);
  EXPECT_TRUE(m.start());
}

TEST(DriveStateMachine, FaultReactionWhileTheDampingFallbackDrives) {
  DriveStateMachine m = Operational();
  m.fault_output(true);  // no fault: no effect
  EXPECT_EQ(m.drive(), DriveState::kOperationEnabled);
  ASSERT_TRUE(m.latch(FaultCode::kVelocityLimit));
  m.fault_output(true);
  EXPECT_EQ(m.drive(), DriveState::kFaultReaction);
  m.fault_output(false);
  EXPECT_EQ(m.drive(), DriveState::kFault);
}

TEST(SensorSupervision, FaultOnTheNthHeldPeriodNotBefore) {
  SensorSupervision s(3);
  s.on_cycle_opened();
  EXPECT_EQ(s.on_held_period(), FaultCode::kNone);
  EXPECT_EQ(s.on_held_period(), FaultCode::kNone);
  EXPECT_EQ(s.on_held_period(), FaultCode::kSensorTimeout);
  EXPECT_EQ(s.streak(), 3u);
}

// Two held periods of three, then `restart`: the count starts again, so two
// more held periods are no fault yet.
void ExpectTheStreakRestartedBy(void (SensorSupervision::*restart)()) {
  SensorSupervision s(3);
  s.on_held_period();
  s.on_held_period();
  (s.*restart)();
  EXPECT_EQ(s.streak(), 0u);
  EXPECT_EQ(s.on_held_period(), FaultCode::kNone);
  EXPECT_EQ(s.on_held_period(), FaultCode::kNone);
}

TEST(SensorSupervision, AFreshSampleEndsTheStreak) {
  ExpectTheStreakRestartedBy(&SensorSupervision::on_fresh_cycle);
}

TEST(SensorSupervision, AnInvalidFrameInTheCycleMakesItSensorInvalid) {
  SensorSupervision s(2);
  s.on_cycle_opened();
  s.on_held_period();
  s.on_invalid_frame();
  EXPECT_EQ(s.on_held_period(), FaultCode::kSensorInvalid);
  // The flag is per cycle: a new cycle without one names a timeout.
  s.on_fresh_cycle();
  s.on_cycle_opened();
  s.on_held_period();
  EXPECT_EQ(s.on_held_period(), FaultCode::kSensorTimeout);
}

TEST(SensorSupervision, SkippedPeriodsOnlyAreTheLoopsFault) {
  SensorSupervision s(5);
  EXPECT_EQ(s.on_skipped_periods(4), FaultCode::kNone);
  EXPECT_EQ(s.on_skipped_periods(1), FaultCode::kTimingOverrun);
  EXPECT_EQ(s.streak(), 5u);
}

TEST(SensorSupervision, ASkippedStreakThatLookedOnceIsTheSensors) {
  SensorSupervision s(5);
  s.on_held_period();
  EXPECT_EQ(s.on_skipped_periods(4), FaultCode::kSensorTimeout);
  SensorSupervision t(5);
  t.on_held_period();
  t.on_invalid_frame();
  EXPECT_EQ(t.on_skipped_periods(10), FaultCode::kSensorInvalid);
}

TEST(SensorSupervision, PreOperationalRestartsTheCount) {
  ExpectTheStreakRestartedBy(&SensorSupervision::on_pre_operational);
}

}  // namespace
}  // namespace mrm::module
