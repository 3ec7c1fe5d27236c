// SPDX-License-Identifier: Apache-2.0
// The simulated amplifier's plausibility check on valid COMMAND frames
// (sim_bus/sim_endpoint.h): a torque beyond the module's limit, or torque
// enabled after the joint's fault EMCY, is no command a joint sends (a
// payload corrupted with a valid CRC): refused, counted, the torque held as
// for a missed command. Torque off always passes, and so does any step.
#include <gtest/gtest.h>

#include "firmware/protocol/codec.h"
#include "sim_bus/sim_endpoint.h"

namespace mrm::sim {
namespace {

constexpr double kLimit = 0.5;

class Amplifier : public ::testing::Test {
 protected:
  Amplifier() { e_.set_torque_limit(0, kLimit); }
  // One cycle with joint 1's command; the torque the amplifier applies.
  double Cycle(double tau, bool enable = true) {
    ++k_;
    e_.hrt_sync_frame(k_);
    CommandMsg m;
    m.cycle = cycle_byte(k_);
    m.alive = alive_.next();
    m.motor_torque_nm = tau;
    m.torque_enable = enable;
    CanFrame f;
    EXPECT_TRUE(written(encode_command(1, m, &f)));
    e_.hrt_on_frame(f);
    double out = -1;
    e_.hrt_close_cycle(&out);
    return out;
  }
  void Emcy(FaultCode fault) {
    EmcyMsg m;
    m.fault = fault;
    m.error_code = static_cast<uint16_t>(emcy_code_for(fault));
    m.error_register = error_register_for(fault);
    CanFrame f;
    EXPECT_TRUE(written(encode_emcy(1, m, &f)));
    e_.hrt_on_frame(f);
  }
  SimEndpoint e_{1, 100, BusFormat::kClassic};
  AliveCounter alive_;
  uint32_t k_ = 0;
};

TEST_F(Amplifier, ATorqueBeyondTheLimitIsRefusedAndTheLastHeld) {
  EXPECT_NEAR(Cycle(0.40), 0.40, 2e-5);
  EXPECT_NEAR(Cycle(0.50), 0.50, 2e-5);  // at the limit: the law clips there
  EXPECT_NEAR(Cycle(0.56), 0.50, 2e-5);  // beyond: held
  EXPECT_EQ(e_.counters().implausible, 1u);
  EXPECT_EQ(e_.counters().missed, 1u);
}

TEST_F(Amplifier, AnyStepWithinTheLimitPasses) {
  EXPECT_NEAR(Cycle(-0.45), -0.45, 2e-5);
  EXPECT_NEAR(Cycle(0.45), 0.45, 2e-5);  // the law's friction compensation flips like this
  EXPECT_EQ(e_.counters().implausible, 0u);
}

TEST_F(Amplifier, NoTorqueAfterTheJointsFaultEmcyUntilItsReset) {
  EXPECT_NEAR(Cycle(0.1), 0.1, 2e-5);
  Emcy(FaultCode::kSensorTimeout);
  EXPECT_EQ(Cycle(0.0, false), 0.0);  // the faulted joint's own: torque off
  EXPECT_NE(Cycle(0.1), 0.1);         // enabled by no joint that faulted
  EXPECT_EQ(e_.counters().implausible, 1u);
  Emcy(FaultCode::kNone);  // CANopen "error reset" after NMT reset-node
  EXPECT_EQ(Cycle(0.0, false), 0.0);
  EXPECT_NEAR(Cycle(0.1), 0.1, 2e-5);
  EXPECT_EQ(e_.counters().implausible, 1u);
}

// mrm-sim's --inject-kind command-payload: the torque's sign bit flipped
// with a valid CRC (0.02 Nm becomes -0.635 Nm), refused as beyond the limit;
// unchecked, the amplifier applies its limit, -0.5 Nm.
TEST(AmplifierInjection, ACorruptedCommandWithAValidCrcIsRefusedOnlyWhenChecked) {
  for (const bool checked : {true, false}) {
    SimEndpoint e(1, 100, BusFormat::kClassic);
    if (checked) e.set_torque_limit(0, kLimit);
    SensorFaultInjection inj;
    inj.joint = 1;
    inj.kind = SensorFaultInjection::kCommandPayload;
    inj.from_cycle = 2;
    inj.cycles = 1;
    e.set_fault_injection(inj);
    AliveCounter alive;
    double applied[3] = {};
    for (uint32_t k = 1; k <= 3; ++k) {
      e.hrt_sync_frame(k);
      CommandMsg m;
      m.cycle = cycle_byte(k);
      m.alive = alive.next();
      m.motor_torque_nm = 0.02;
      m.torque_enable = true;
      CanFrame f;
      ASSERT_TRUE(written(encode_command(1, m, &f)));
      e.hrt_on_frame(f);
      e.hrt_close_cycle(&applied[k - 1]);
    }
    EXPECT_NEAR(applied[0], 0.02, 2e-5);
    EXPECT_NEAR(applied[2], 0.02, 2e-5);
    if (checked) {
      EXPECT_NEAR(applied[1], 0.02, 2e-5);  // held
      EXPECT_EQ(e.counters().implausible, 1u);
    } else {
      EXPECT_NEAR(applied[1], 0.02 - (1 << 15) * 2e-5, 2e-5);  // the plant clips it
      EXPECT_EQ(e.counters().implausible, 0u);
    }
  }
}

}  // namespace
}  // namespace mrm::sim
