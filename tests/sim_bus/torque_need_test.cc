// SPDX-License-Identifier: Apache-2.0
// sim_bus/torque_need.h: the inverse dynamics against the plant itself (the
// torque it computes, fed open loop into the plant from the trajectory's
// start, reproduces the trajectory; without the rotor terms it does not), the
// 12-joint chain's motors against their trajectories, and the largest
// amplitude factor at its bound.
#include "sim_bus/torque_need.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bench_config/bench_loader.h"
#include "firmware/control/trajectory.h"
#include "sim_bus/plant.h"

namespace mrm::sim {
namespace {

BenchConfig load(const char* file) {
  BenchConfig b;
  std::string error;
  EXPECT_TRUE(config::load_bench(std::string(MRM_SOURCE_DIR) + "/config/" + file, &b, &error))
      << error;
  return b;
}

// Open loop: the frictionless plant driven by motor_torque at each interval's middle (held
// over 0.1 ms), from the trajectory's state at 0, for 0.5 s; the largest
// |q - q_d| over the joints.
double open_loop_error(const BenchConfig& b, PlantParams p, ArmRotors rotors) {
  // Without friction: open loop, a velocity a hair off the reference's at a
  // reversal flips the stiction torque (0.07 Nm, 50x the chain's inertial
  // need), so the run would test the stiction, not the dynamics. The friction
  // term is the plant's own function (Plant::friction), called as is.
  for (int i = 0; i < p.n; ++i) {
    TrueFriction& f = p.joints[i].friction;
    f.bf_nms_per_rad = f.fc_nm = f.fs_nm = f.fq_amplitude_nm = 0.0;
  }
  p.integrator = Integrator::kRk4;
  p.substeps_per_cycle = 10;
  const Situation& sit = b.situations.at("fusion");
  const int n = p.n;
  std::vector<control::SineTrajectory> traj;
  for (int i = 0; i < n; ++i) traj.push_back(joint_trajectory(b, sit, i));
  auto ref = [&](double t, double* q, double* qd, double* qdd) {
    for (int i = 0; i < n; ++i) {
      const control::JointReference r = traj[i].evaluate(t);
      q[i] = r.q;
      qd[i] = r.qd;
      qdd[i] = r.qdd;
    }
  };
  double q[kMaxJoints], qd[kMaxJoints], qdd[kMaxJoints], tau[kMaxJoints];
  ref(0.0, q, qd, qdd);
  Plant plant(p);
  VecN q0(n), qd0(n), hold(n);
  for (int i = 0; i < n; ++i) q0[i] = q[i], qd0[i] = qd[i];
  plant.reset(q0, qd0);
  constexpr double kStep = 1e-4;
  const auto no_contact = [](double, int) { return 0.0; };
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    ref((k + 0.5) * kStep, q, qd, qdd);
    motor_torque(p, q, qd, qdd, tau, nullptr, rotors);
    for (int i = 0; i < n; ++i) hold[i] = tau[i];
    plant.advance(hold, kStep, k * kStep, no_contact);
    ref((k + 1) * kStep, q, qd, qdd);
    for (int i = 0; i < n; ++i) worst = std::max(worst, std::fabs(plant.state().q[i] - q[i]));
  }
  return worst;
}

TEST(TorqueNeed, ReproducesTheTrajectoryOpenLoop) {
  const BenchConfig b = load("chain_6joint.yaml");  // gravity on, planar path
  const double with_rotors = open_loop_error(b, b.plant, ArmRotors::kRigid);
  const double without = open_loop_error(b, b.plant, ArmRotors::kNone);
  EXPECT_LT(with_rotors, 1e-7) << "without the rotors: " << without;
  EXPECT_GT(without, 100 * with_rotors);  // the rotors' terms matter: the test sees them
}

TEST(TorqueNeed, ReproducesTheTrajectoryOnAlternatingAxes) {
  const BenchConfig b = load("chain_6joint.yaml");
  PlantParams p = b.plant;  // the plant's general path (arm_terms with R(q))
  for (int i = 1; i < p.n; i += 2) p.joints[i].axis = JointAxis::kPerpendicular;
  EXPECT_LT(open_loop_error(b, p, ArmRotors::kRigid), 1e-7);
}

// config/chain_12joint.yaml says its motors carry the full-amplitude
// trajectories (joints 1-4 at config/chain_6joint.yaml's 1, 1, 0.6, 0.6) with
// the contact's bound, at most 0.2x tau_max: the law, not the motor, is what
// loses joint 1 there.
TEST(TorqueNeed, TwelveJointChainWithinTauMaxAtFullAmplitude) {
  const BenchConfig b = load("chain_12joint.yaml");
  ASSERT_EQ(b.n(), 12);
  const double full[4] = {1.0, 1.0, 0.6, 0.6};
  std::vector<double> scale(b.n(), 1.0);
  for (int i = 0; i < 4; ++i) scale[i] = full[i] / b.joints[i].trajectory_scale;
  for (const auto& [name, sit] : b.situations) {
    const std::vector<JointTorqueNeed> need = torque_need(b, sit, 5e-3, scale);
    for (int i = 0; i < b.n(); ++i) {
      EXPECT_LT(need[i].worst_nm(), 0.2 * need[i].tau_max_nm) << name << " joint " << i + 1;
      EXPECT_GT(need[i].peak_nm, 0.06) << name << " joint " << i + 1;  // the stiction's 0.07 Nm
    }
  }
}

// With tau_max lowered below what the chain's joint 1 needs, the factor found
// is the largest that fits: at it the worst case is within tau_max, a step
// above it is not.
TEST(TorqueNeed, LargestAmplitudeFactorIsTheBound) {
  BenchConfig b = load("chain_12joint.yaml");
  double peak = 0;
  for (const auto& [name, sit] : b.situations)
    peak = std::max(peak, torque_need(b, sit, 5e-3)[0].worst_nm());
  for (auto& [cond, joints] : b.control) joints[0].tau_max_nm = 0.97 * peak;
  const std::vector<int> scaled = {0, 1, 2, 3};
  const double c = largest_amplitude_factor(b, 0, scaled, 5e-3, 1.0, 1e-4);
  ASSERT_GT(c, 0.0);
  ASSERT_LT(c, 1.0);
  auto worst_at = [&](double f) {
    std::vector<double> scale(b.n(), 1.0);
    for (int j : scaled) scale[j] = f;
    double w = 0;
    for (const auto& [name, sit] : b.situations) {
      w = std::max(w, torque_need(b, sit, 5e-3, scale)[0].worst_nm());
    }
    return w;
  };
  const double tau_max = b.control.begin()->second[0].tau_max_nm;
  EXPECT_LE(worst_at(c), tau_max);
  EXPECT_GT(worst_at(c + 2e-4), tau_max);
}

}  // namespace
}  // namespace mrm::sim
