// SPDX-License-Identifier: Apache-2.0
// The rigid sensor (theta = q): the state's terms and the motion they give,
// with the sensor torque from the rotor's spin equation.
#include "sim_bus/plant.h"

#include <cmath>

#include "sim_bus/cholesky.h"
#include "sim_bus/plant_math.h"

namespace mrm::sim {

using cholesky::kStride;

// x = [q, qd] (theta = q). The 2-joint bench in closed form (the same
// equations as chain_terms plus the rotors' R for n = 2), other n by
// chain_terms (+ R) or arm_terms.
void Plant::rigid_terms(const double* x, bool with_slope, RigidTerms* t) const {
  const int n = n_;
  const double* q = x;
  const double* qd = x + n;
  if (kind_ == Kind::kRigid2) {
    link_terms2(q, qd, &t->arm);
  } else {
    if (general_) {  // mass with R(q), bias with the rotors
      arm_terms(p_, q, qd, nullptr, ArmRotors::kRigid, &t->arm);
      for (int i = 0; i < n; ++i) {
        for (int l = 0; l <= i; ++l) t->arm.mass[i][l] += rotor_[i][l];  // 0: the bits as they were
      }
    } else {  // M_L + R, the lower triangle (all the plant reads)
      chain_terms_lower(p_, q, qd, rotor_, t->arm.mass, t->arm.bias);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (with_slope) {
      double slope;
      t->friction[i] = friction(p_.joints[i].friction, qd[i], q[i], &slope);
      t->slope[i] = gear_[i] * std::fmax(0.0, slope);
    } else {
      t->friction[i] = friction(p_.joints[i].friction, qd[i], q[i]);
    }
  }
}

// (M_L + R) qdd = gamma (tau - f - d_B) + d_A - bias: the 2x2 inverse, else
// one n x n Cholesky solve.
void Plant::rigid_motion(const RigidTerms& t, const double* x, const double* tau,
                         const double* dist, double* dx, double* tau_sensor, double* force) const {
  const int n = n_;
  const double* qd = x + n;
  double rhs[kStride], drive[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    const double motor = tau[i] - t.friction[i] - (mode_b_ ? dist[i] : 0.0);
    drive[i] = gear_[i] * motor;
    rhs[i] = drive[i] - t.arm.bias[i] + (mode_b_ ? 0.0 : dist[i]);
    dx[i] = qd[i];
  }
  if (force) {  // the ROS2 step solves with M + gamma dt D
    for (int i = 0; i < n; ++i) force[i] = rhs[i];
    return;
  }
  if (kind_ == Kind::kRigid2) {
    const double m11 = t.arm.mass[0][0], m12 = t.arm.mass[1][0], m22 = t.arm.mass[1][1];
    const double inv_det = 1.0 / (m11 * m22 - m12 * m12);
    const double a1 = (m22 * rhs[0] - m12 * rhs[1]) * inv_det;
    const double a2 = (m11 * rhs[1] - m12 * rhs[0]) * inv_det;
    dx[2] = a1;
    dx[3] = a2;
    if (tau_sensor) {
      tau_sensor[0] = drive[0] - rotor_im_[0] * gear_[0] * (gear_[0] * a1);
      tau_sensor[1] = drive[1] - rotor_im_[1] * gear_[1] * (gear_[1] * a2 + a1);
    }
    return;
  }
  double m[kStride][kStride];
  for (int i = 0; i < n; ++i) {
    for (int l = 0; l <= i; ++l) m[i][l] = t.arm.mass[i][l];
  }
  cholesky::solve(m, rhs, n);
  for (int i = 0; i < n; ++i) dx[n + i] = rhs[i];
  if (tau_sensor) {
    // The rotor's spin equation: Im ds_i/dt = tau - f - d_B - tau_sensor / gamma, with
    // ds_i/dt = gamma qdd_i + sum_{j<i} (z_i' z_j) qdd_j (+ spin_accel_i).
    double prior = 0.0;  // sum_{j<i} qdd_j (parallel axes)
    for (int i = 0; i < n; ++i) {
      double coupled = prior;
      if (general_) {
        coupled = t.arm.spin_accel[i];
        for (int j = 0; j < i; ++j) coupled += t.arm.axis_dot[i][j] * rhs[j];
      }
      tau_sensor[i] = drive[i] - rotor_im_[i] * gear_[i] * (gear_[i] * rhs[i] + coupled);
      prior += rhs[i];
    }
  }
}

}  // namespace mrm::sim
