// SPDX-License-Identifier: Apache-2.0
// The spring sensor: the 2n system in [q; theta], the spring's torque, and its
// ROS2 step, linearly implicit in the spring (stiffness and damping) and in the
// rotor friction's velocity slope.
#include "sim_bus/plant.h"

#include <cmath>

#include "sim_bus/cholesky.h"

namespace mrm::sim {

using cholesky::kStride;

// x = [q, qd, theta, thetad]. M [qdd; thetadd] = rhs in [q; theta] (M's lower
// triangle), the spring torques ts and (slope not null) gamma_i max(0, f_i'(thd_i)).
void Plant::spring_system(const double* x, const double* tau, const double* dist,
                          double (*m)[kStride], double* rhs, double* ts, double* slope) const {
  const int n = n_;
  const double* q = x;
  const double* qd = x + n;
  const double* th = x + 2 * n;
  const double* thd = x + 3 * n;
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
    if (n == 2) {  // the rigid kind's closed form, links only (plant.cc)
      link_terms2(q, qd, &t);
    } else {
      chain_terms(p_, q, qd, t.mass, t.bias);
    }
    for (int a = 0; a < 2 * n; ++a) {
      for (int b = 0; b <= a; ++b) m[a][b] = rotor_[a][b];
    }
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b <= a; ++b) m[a][b] += t.mass[a][b];
    }
  }
  for (int i = 0; i < n; ++i) {
    ts[i] = spring_torque(i, x);
    double f;
    if (slope) {
      double s;
      f = friction(p_.joints[i].friction, thd[i], th[i], &s);
      slope[i] = gear_[i] * std::fmax(0.0, s);
    } else {
      f = friction(p_.joints[i].friction, thd[i], th[i]);
    }
    const double motor = tau[i] - f - (mode_b_ ? dist[i] : 0.0);
    rhs[i] = ts[i] - t.bias[i] + (mode_b_ ? 0.0 : dist[i]);
    rhs[n + i] = gear_[i] * motor - ts[i];
    if (general_) rhs[n + i] -= rotor_im_[i] * gear_[i] * t.spin_accel[i];
  }
}

void Plant::derivative_spring(const double* x, const double* tau, const double* dist, double* dx,
                              double* tau_sensor) const {
  const int n = n_;
  double m[kStride][kStride], rhs[kStride], ts[kMaxJoints];
  spring_system(x, tau, dist, m, rhs, ts, nullptr);
  cholesky::solve(m, rhs, 2 * n);
  for (int i = 0; i < n; ++i) {
    dx[i] = x[n + i];
    dx[n + i] = rhs[i];
    dx[2 * n + i] = x[3 * n + i];
    dx[3 * n + i] = rhs[n + i];
  }
  if (tau_sensor) {
    for (int i = 0; i < n; ++i) tau_sensor[i] = ts[i];
  }
}

// ROS2 (plant.h) on the spring model. With p = [q; theta], v = [qd; thetad]
// the stiff part of f is linear: M dv/dt = -K p - (C + D) v + ..., where
// K = k [I -I; -I I], C the same with the dampers c_i, D = diag(0, gamma f')
// the rotor friction's slope. A = [0 I; -M^-1 K, -M^-1 (C + D)], and
// (I - g dt A) k = F is, with S = M + g dt (C + D) + (g dt)^2 K (symmetric
// positive definite): S k_v = M F_v - g dt K F_p, k_p = F_p + g dt k_v.
// M, C, D and K are the step's start's (a W-method keeps its order with any A);
// for the linear spring that A is its exact Jacobian, so the spring's mode is
// integrated L-stably at any step. gamma = 1 - 1/sqrt 2, the other root of
// ROS2's L-stability condition (the rigid kinds take 1 + 1/sqrt 2): on a
// lightly damped mode at omega dt = 0.36 (the 5e4 Nm/rad sensor at 4 steps) it
// keeps the amplitude to 5e-5 a step and the phase to 0.5 %, where 1 + 1/sqrt 2
// damps 4 % a step; the spring's ringing is what the sensed torque shows.
void Plant::rosenbrock2_spring_step(const double* tau, const double* d0, const double* d1,
                                    double dt) {
  cholesky::with_order(
      n_, [&](auto order) { rosenbrock2_spring_step_n<decltype(order)::value>(tau, d0, d1, dt); });
}

template <int N>
void Plant::rosenbrock2_spring_step_n(const double* tau, const double* d0, const double* d1,
                                      double dt) {
  constexpr double kGamma = 0.29289321881345247560;  // 1 - 1/sqrt(2): see above
  const int n = N > 0 ? N : n_;
  const int dim = 4 * n;  // dim_ of the spring model
  const double k = p_.spring_stiffness_nm_per_rad;
  const double gdt = kGamma * dt;
  double m[kStride][kStride], s[kStride][kStride], b[kStride], ts[kMaxJoints], slope[kMaxJoints];
  double k1[kMaxDim], k2[kMaxDim], x[kMaxDim], f2[kMaxDim];
  spring_system(x_, tau, d0, m, b, ts, slope);
  for (int a = 0; a < 2 * n; ++a) {
    for (int c = 0; c <= a; ++c) s[a][c] = m[a][c];
  }
  for (int i = 0; i < n; ++i) {
    const double kc = gdt * spring_damping_[i] + gdt * gdt * k;  // g dt C + (g dt)^2 K
    s[i][i] += kc;
    s[n + i][n + i] += kc + gdt * slope[i];
    s[n + i][i] -= kc;
  }
  cholesky::factor(s, 2 * n);
  // One stage: b = M F_v on entry; S k_v = b - g dt K F_p, k_p = F_p + g dt k_v.
  // fp: F_p as [q rows; theta rows].
  const auto stage = [&](const double* fp, double* kk) {
    for (int i = 0; i < n; ++i) {
      const double kd = gdt * k * (fp[i] - fp[n + i]);  // (g dt K F_p): +kd on q_i, -kd on theta_i
      b[i] -= kd;
      b[n + i] += kd;
    }
    cholesky::substitute(s, b, 2 * n);
    for (int i = 0; i < n; ++i) {
      kk[n + i] = b[i];
      kk[3 * n + i] = b[n + i];
      kk[i] = fp[i] + gdt * b[i];
      kk[2 * n + i] = fp[n + i] + gdt * b[n + i];
    }
  };
  // Stage 1: M F_v = rhs (in b), F_p = v.
  double fp[kStride], fv[kStride];
  for (int i = 0; i < n; ++i) {
    fp[i] = x_[n + i];
    fp[n + i] = x_[3 * n + i];
  }
  stage(fp, k1);
  for (int i = 0; i < dim; ++i) x[i] = x_[i] + dt * k1[i];
  derivative_spring(x, tau, d1, f2, nullptr);
  // Stage 2: F = f(t + dt, x) - 2 k1; b = M F_v (M symmetric, lower stored).
  for (int i = 0; i < n; ++i) {
    fp[i] = f2[i] - 2.0 * k1[i];
    fp[n + i] = f2[2 * n + i] - 2.0 * k1[2 * n + i];
    fv[i] = f2[n + i] - 2.0 * k1[n + i];
    fv[n + i] = f2[3 * n + i] - 2.0 * k1[3 * n + i];
  }
  for (int a = 0; a < 2 * n; ++a) {
    double sum = 0.0;
    for (int c = 0; c < 2 * n; ++c) sum += (c <= a ? m[a][c] : m[c][a]) * fv[c];
    b[a] = sum;
  }
  stage(fp, k2);
  for (int i = 0; i < dim; ++i) x_[i] += dt * (1.5 * k1[i] + 0.5 * k2[i]);
  start_terms_valid_ = false;
}

}  // namespace mrm::sim
