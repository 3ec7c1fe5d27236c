// SPDX-License-Identifier: Apache-2.0
// Identification on members of the module family, against the plant's true
// values (which only the test reads): fc, fs, bf within 10 %, f_tau within
// 25 %, the motor-side inertia (rotor plus reflected link, M_ii / gamma^2 of
// the rigid plant's mass matrix at the posture the fit reports) within 5 %,
// the torque sensor's bias within 1e-3 Nm; and the motion stayed inside the
// user's limits, read from the trace.
#include <gtest/gtest.h>

#include <cmath>

#include "identify/signal.h"
#include "sim_bus/chain_dynamics.h"
#include "tests/identify/identify_run.h"

namespace mrm {
namespace {

double relative(double estimate, double truth) { return std::fabs(estimate / truth - 1.0); }

// The motor-side inertia of joint i at the given angles: (M_L + R)_ii / gamma^2.
double true_motor_inertia(const sim::PlantParams& p, const std::vector<double>& angles, int i) {
  double q[sim::kMaxJoints] = {}, qd[sim::kMaxJoints] = {};
  for (size_t k = 0; k < angles.size(); ++k) q[k] = angles[k];
  sim::ArmTerms t;
  sim::arm_terms(p, q, qd, nullptr, sim::ArmRotors::kRigid, &t);
  const double g = p.joints[i].gear_ratio;
  return t.mass[i][i] / (g * g);
}

class FamilyAccuracy : public ::testing::TestWithParam<const char*> {};

TEST_P(FamilyAccuracy, IdentifiedWithinTheStatedBounds) {
  test::IdentifiedMember m;
  module::IdentificationParams limits;
  test::identify_member(std::string(MRM_SOURCE_DIR "/config/") + GetParam(), limits, &m);
  ASSERT_FALSE(HasFatalFailure());
  for (int i = 0; i < m.bench.plant.n; ++i) {
    SCOPED_TRACE("joint " + std::to_string(i + 1));
    const identify::JointIdentification& id = m.joints[static_cast<size_t>(i)];
    ASSERT_TRUE(id.ok) << id.error;
    const sim::TrueFriction& f = m.bench.plant.joints[i].friction;
    EXPECT_LT(relative(id.friction.fc.value, f.fc_nm), 0.10) << id.friction.fc.value;
    EXPECT_LT(relative(id.friction.fs.value, f.fs_nm), 0.10) << id.friction.fs.value;
    EXPECT_LT(relative(id.friction.bf.value, f.bf_nms_per_rad), 0.10) << id.friction.bf.value;
    EXPECT_LT(relative(id.friction.ftau.value, f.ftau_s2_per_rad2), 0.25) << id.friction.ftau.value;
    EXPECT_LT(std::fabs(id.bias_nm.value - m.bench.plant.sensors.torque_bias_nm), 1e-3)
        << id.bias_nm.value;
    ASSERT_EQ(id.inertia.size(), static_cast<size_t>(limits.postures));
    for (const identify::PostureInertia& p : id.inertia) {
      const double truth = true_motor_inertia(m.bench.plant, p.angles, i);
      EXPECT_LT(relative(p.motor_inertia.value, truth), 0.05)
          << p.motor_inertia.value << " against " << truth;
    }
    // Inside the limits, from the trace: the angle around the entry angle,
    // the velocity of consecutive samples, the command.
    const identify::JointSeries& s = m.series.joints[static_cast<size_t>(i)];
    double q0 = 0.0, worst_q = 0.0, worst_v = 0.0, worst_tau = 0.0;
    bool entered = false;
    for (size_t k = 1; k < s.q.size(); ++k) {
      if (!s.enabled[k]) continue;
      if (!entered) q0 = s.q[k - 1], entered = true;
      worst_q = std::fmax(worst_q, std::fabs(s.q[k] - q0));
      worst_tau = std::fmax(worst_tau, std::fabs(s.tau[k]));
    }
    const std::vector<double> v =
        identify::first_difference(identify::smooth(s.q, 8), m.bench.period_s);
    for (size_t k = 0; k < v.size(); ++k) {
      if (s.enabled[k]) worst_v = std::fmax(worst_v, std::fabs(v[k]));
    }
    EXPECT_TRUE(entered);
    EXPECT_LE(worst_q, limits.span_rad);
    EXPECT_LE(worst_v, limits.velocity_max_rad_s);
    EXPECT_LE(worst_tau, limits.torque_max_nm + 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Members, FamilyAccuracy,
                         ::testing::Values("bench_2joint.yaml", "family/j2_heavy_fric_high.yaml",
                                           "family/j2_light_fric_low.yaml",
                                           "family/j3_light_end.yaml", "family/j2_spring.yaml"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string s = info.param;
                           std::string out;
                           for (char c : s.substr(0, s.find('.')))
                             out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return out;
                         });

// The heavy member: its base joint lags the fastest sweep (the torque limit)
// and, once its gains catch up, used to overshoot the velocity limit and
// fault. It now brakes at 0.9 of the limit and the run completes inside the
// limits; the outer joints' friction is identified within the bounds. (The
// base joint's fastest blocks are spoiled by the braking: its bf and bias
// miss, docs/commissioning.md.)
TEST(HeavyMember, TheIdentificationRunStaysInsideTheLimits) {
  test::IdentifiedMember m;
  test::identify_member(MRM_SOURCE_DIR "/config/family/j3_heavy_fric_low.yaml",
                        module::IdentificationParams{}, &m);
  ASSERT_FALSE(HasFatalFailure());
  for (int i = 0; i < m.bench.plant.n; ++i) {
    EXPECT_EQ(m.series.joints[static_cast<size_t>(i)].fault, FaultCode::kNone) << "joint " << i + 1;
  }
  for (int i = 1; i < m.bench.plant.n; ++i) {
    const identify::JointIdentification& id = m.joints[static_cast<size_t>(i)];
    ASSERT_TRUE(id.ok) << id.error;
    const sim::TrueFriction& f = m.bench.plant.joints[i].friction;
    EXPECT_LT(relative(id.friction.fc.value, f.fc_nm), 0.10) << "joint " << i + 1;
    EXPECT_LT(relative(id.friction.fs.value, f.fs_nm), 0.10) << "joint " << i + 1;
    EXPECT_LT(relative(id.friction.bf.value, f.bf_nms_per_rad), 0.10) << "joint " << i + 1;
  }
}

}  // namespace
}  // namespace mrm
