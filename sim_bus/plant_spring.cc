// SPDX-License-Identifier: Apache-2.0
// The spring sensor: the 2n system in [q; theta] and the spring's torque.
#include "sim_bus/plant.h"

#include "sim_bus/cholesky.h"

namespace mrm::sim {

using cholesky::kStride;

// x = [q, qd, theta, thetad]. Stiff spring: 2n system in [q; theta].
void Plant::derivative_spring(const double* x, const double* tau, const double* dist, double* dx,
                              double* tau_sensor) const {
  const int n = n_;
  const double* q = x;
  const double* qd = x + n;
  const double* th = x + 2 * n;
  const double* thd = x + 3 * n;
  double m[kStride][kStride], rhs[kStride], ts[kMaxJoints];
  ArmTerms t;
  if (general_) {
    // [q, q]: links and the rotors' inertia carried by earlier joints; [theta_i, q_j]:
    // Im gamma z_i' z_j; [theta_i, theta_i]: Im gamma^2; theta_i's bias Im gamma spin_accel_i.
    arm_terms(p_, q, qd, thd, ArmRotors::kSpring, &t);
    for (int a = 0; a < n; ++a) {
      const double ig = rotor_im_[a] * gear_[a];
      for (int b = 0; b <= a; ++b) m[a][b] = t.mass[a][b];
      for (int b = 0; b < n; ++b) m[n + a][b] = ig * t.axis_dot[a][b];
      for (int b = 0; b < a; ++b) m[n + a][n + b] = 0.0;
      m[n + a][n + a] = ig * gear_[a];
    }
  } else {
    chain_terms(p_, q, qd, t.mass, t.bias);
    for (int a = 0; a < 2 * n; ++a) {
      for (int b = 0; b <= a; ++b) m[a][b] = rotor_[a][b];
    }
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b <= a; ++b) m[a][b] += t.mass[a][b];
    }
  }
  for (int i = 0; i < n; ++i) {
    ts[i] = p_.spring_stiffness_nm_per_rad * (th[i] - q[i]) + spring_damping_[i] * (thd[i] - qd[i]);
    const double motor =
        tau[i] - friction(p_.joints[i].friction, thd[i], th[i]) - (mode_b_ ? dist[i] : 0.0);
    rhs[i] = ts[i] - t.bias[i] + (mode_b_ ? 0.0 : dist[i]);
    rhs[n + i] = gear_[i] * motor - ts[i];
    if (general_) rhs[n + i] -= rotor_im_[i] * gear_[i] * t.spin_accel[i];
  }
  cholesky::solve(m, rhs, 2 * n);
  for (int i = 0; i < n; ++i) {
    dx[i] = qd[i];
    dx[n + i] = rhs[i];
    dx[2 * n + i] = thd[i];
    dx[3 * n + i] = rhs[n + i];
  }
  if (tau_sensor) {
    for (int i = 0; i < n; ++i) tau_sensor[i] = ts[i];
  }
}

}  // namespace mrm::sim
