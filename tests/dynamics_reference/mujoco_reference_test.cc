// SPDX-License-Identifier: Apache-2.0
// The plant's rigid-body terms (sim_bus/chain_dynamics.h) against a second
// independent implementation, MuJoCo (Debian libmujoco-dev), on the models
// mujoco_peer/mjcf.h writes from the same parameters: the links' mass matrix
// (mj_fullM), C(q, qd) qd + G(q) (mj_rne without accelerations) and the
// forward dynamics (mj_forward's qacc under applied joint torques) on random
// planar and spatial arms and states.
//
// The rotors: MuJoCo's armature is the rotor's Im gamma^2 on the diagonal
// only; the rest of eq. (1)'s R(q) is not in MuJoCo (mjcf.h). So the terms
// are compared for the links alone (no armature), the forward dynamics with
// the armature against the links' terms plus that same diagonal, and the
// plant's rigid-rotor mass is shown to differ from MuJoCo's armature model
// by exactly the coupling part of R (planar arms, where R is constant). The
// coupling itself is checked against the Lagrangian in kdl_reference_test.cc.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "mujoco_peer/mjcf.h"
#include "sim_bus/chain_dynamics.h"
#include "sim_bus/cholesky.h"
#include "tests/dynamics_reference/random_arms.h"

namespace mrm::sim {
namespace {

using reference::max_abs;
using reference::random_arm;
using reference::random_state;

constexpr int kStates = 200;  // random arms x states per case, n 1..7

// MuJoCo's terms at one state; tau (link side) applied for qacc.
struct MjTerms {
  std::vector<double> mass, bias, qacc;  // mass row-major n x n
};

MjTerms mujoco_terms(const PlantParams& p, bool armature, const std::vector<double>& q,
                     const std::vector<double>& qd, const std::vector<double>& tau) {
  std::string error;
  mujoco_peer::MjcfOptions options;
  options.armature = armature;
  mjModel* m = mujoco_peer::load_arm_model(p, options, &error);
  EXPECT_NE(m, nullptr) << error;
  MjTerms t;
  if (!m) return t;
  mjData* d = mj_makeData(m);
  const int n = p.n;
  EXPECT_EQ(m->nv, n);
  for (int i = 0; i < n; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = qd[i];
    d->qfrc_applied[i] = tau[i];
  }
  mj_forward(m, d);
  t.mass.resize(n * n);
  mj_fullM(m, t.mass.data(), d->qM);
  t.bias.resize(n);
  mj_rne(m, d, 0, t.bias.data());
  t.qacc.assign(d->qacc, d->qacc + n);
  mj_deleteData(d);
  mj_deleteModel(m);
  return t;
}

double rel(double a, double b, double scale) { return std::fabs(a - b) / scale; }

// Links only: arm_terms(kNone) and, for parallel axes, chain_terms' closed
// form against mj_fullM and mj_rne; the forward dynamics with the armature:
// (M_L + diag(Im gamma^2)) qdd = tau - bias solved by the plant's Cholesky
// against MuJoCo's qacc.
void compare(bool spatial, double tol, const char* what) {
  std::mt19937 rng(spatial ? 0x3C0A57 : 0x3C0A58);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  double w_mass = 0.0, w_bias = 0.0, w_planar = 0.0, w_acc = 0.0;
  for (int s = 0; s < kStates; ++s) {
    const int n = 1 + s % 7;
    const PlantParams p = random_arm(n, spatial, &rng);
    std::vector<double> q, qd, tau(n);
    random_state(n, &rng, &q, &qd);
    for (double& v : tau) v = torque(rng);
    const MjTerms links = mujoco_terms(p, false, q, qd, tau);
    const MjTerms rotors = mujoco_terms(p, true, q, qd, tau);
    ASSERT_EQ(static_cast<int>(links.mass.size()), n * n);
    ASSERT_EQ(static_cast<int>(rotors.qacc.size()), n);
    ArmTerms t;
    arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kNone, &t);
    const double mscale = max_abs(links.mass), bscale = std::max(max_abs(links.bias), 1e-12);
    double plan_mass[kMaxJoints][kMaxJoints], plan_bias[kMaxJoints];
    const bool parallel = all_axes_parallel(p);
    if (parallel) chain_terms(p, q.data(), qd.data(), plan_mass, plan_bias);
    double m[cholesky::kStride][cholesky::kStride], acc[cholesky::kStride];
    for (int i = 0; i < n; ++i) {
      w_bias = std::max(w_bias, rel(t.bias[i], links.bias[i], bscale));
      if (parallel) w_planar = std::max(w_planar, rel(plan_bias[i], links.bias[i], bscale));
      for (int k = 0; k < n; ++k) {
        w_mass = std::max(w_mass, rel(t.mass[i][k], links.mass[i * n + k], mscale));
        if (parallel) {
          w_planar = std::max(w_planar, rel(plan_mass[i][k], links.mass[i * n + k], mscale));
        }
        m[i][k] = t.mass[i][k];
      }
      const JointPlantParams& j = p.joints[i];
      m[i][i] += j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio;
      acc[i] = tau[i] - t.bias[i];
    }
    cholesky::solve(m, acc, n);
    const double ascale = max_abs(rotors.qacc);
    for (int i = 0; i < n; ++i) w_acc = std::max(w_acc, rel(acc[i], rotors.qacc[i], ascale));
  }
  std::printf(
      "%s, %d random arms (n 1..7) and states against MuJoCo %s: worst relative error "
      "mass %.2e, bias %.2e (arm_terms), forward dynamics %.2e",
      what, kStates, mj_versionString(), w_mass, w_bias, w_acc);
  if (!spatial) std::printf("; mass and bias %.2e (chain_terms)", w_planar);
  std::printf("\n");
  EXPECT_LT(w_mass, tol);
  EXPECT_LT(w_bias, tol);
  EXPECT_LT(w_acc, tol);
  if (!spatial) {
    EXPECT_LT(w_planar, tol);
  }
}

// Both in double precision, O(n^2) (n^3 for the solve) operations on values
// of order 1: to 1e-12 of the largest entry (measured: the printed line).
constexpr double kTol = 1e-12;

TEST(MujocoReference, PlanarArmsMatchMujoco) { compare(false, kTol, "planar"); }

TEST(MujocoReference, SpatialArmsMatchMujoco) { compare(true, kTol, "spatial"); }

// The plant's rigid-rotor mass M_L + R minus MuJoCo's M_L + diag(Im gamma^2)
// is the coupling of eq. (1) that MuJoCo lacks, for parallel axes
// sum_i Im_i (a_i a_i' - gamma_i^2 e_i e_i'), a_i = gamma_i e_i + sum_{j<i} e_j,
// and nothing else; and it is not negligible (it is what the peer bench's
// trajectories differ by).
TEST(MujocoReference, RigidRotorsDifferFromArmatureByTheCoupling) {
  std::mt19937 rng(0x3C0A59);
  double worst = 0.0, smallest_share = 1.0;
  for (int s = 0; s < kStates; ++s) {
    const int n = 2 + s % 6;
    const PlantParams p = random_arm(n, false, &rng);
    std::vector<double> q, qd, tau(n, 0.0);
    random_state(n, &rng, &q, &qd);
    const MjTerms mj = mujoco_terms(p, true, q, qd, tau);
    ASSERT_EQ(static_cast<int>(mj.mass.size()), n * n);
    ArmTerms t;
    arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kRigid, &t);
    const double mscale = max_abs(mj.mass);
    double coupling_size = 0.0;
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        double coupling = 0.0;
        for (int i = std::max(a, b); i < n; ++i) {
          const JointPlantParams& j = p.joints[i];
          const double ca = a == i ? j.gear_ratio : 1.0, cb = b == i ? j.gear_ratio : 1.0;
          coupling += j.rotor_inertia_kgm2 * (ca * cb - (a == i && b == i ? ca * cb : 0.0));
        }
        coupling_size = std::max(coupling_size, std::fabs(coupling));
        worst = std::max(worst, rel(t.mass[a][b] - mj.mass[a * n + b], coupling, mscale));
      }
    }
    smallest_share = std::min(smallest_share, coupling_size / mscale);
  }
  std::printf(
      "rigid rotors, %d random planar arms (n 2..7): plant mass - MuJoCo armature mass = "
      "eq. (1)'s coupling to %.2e of the largest entry; the coupling is at least %.2e of it\n",
      kStates, worst, smallest_share);
  EXPECT_LT(worst, kTol);
  EXPECT_GT(smallest_share, 1e-6);  // present in every arm: MuJoCo's model is not the plant's
}

}  // namespace
}  // namespace mrm::sim
