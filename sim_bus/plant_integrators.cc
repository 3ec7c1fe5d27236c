// SPDX-License-Identifier: Apache-2.0
// The steps of Plant::advance: RK4 (any model) and ROS2 (the rigid sensor).
#include "sim_bus/plant.h"

#include "sim_bus/cholesky.h"

namespace mrm::sim {

using cholesky::kStride;

void Plant::rk4_step(const double* tau, const double* d0, const double* dm, const double* d1,
                     double dt) {
  const int dim = dim_;
  double k1[kMaxDim], k2[kMaxDim], k3[kMaxDim], k4[kMaxDim], x[kMaxDim];
  const double half = 0.5 * dt;
  derivative(x_, tau, d0, k1, nullptr);
  for (int i = 0; i < dim; ++i) x[i] = x_[i] + half * k1[i];
  derivative(x, tau, dm, k2, nullptr);
  for (int i = 0; i < dim; ++i) x[i] = x_[i] + half * k2[i];
  derivative(x, tau, dm, k3, nullptr);
  for (int i = 0; i < dim; ++i) x[i] = x_[i] + dt * k3[i];
  derivative(x, tau, d1, k4, nullptr);
  const double w = dt / 6.0;
  for (int i = 0; i < dim; ++i) x_[i] += w * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  start_terms_valid_ = false;
}

// ROS2 (see plant.h). W = I - gamma dt A with A = [0 I; 0 -M^-1 D], D = diag(slope):
// W k = F is k_v = (M + gamma dt D)^-1 M F_v, k_q = F_q + gamma dt k_v. M and D are
// those of the step's start (a W-method keeps its order with any A).
void Plant::rosenbrock2_step(const double* tau, const double* d0, const double* d1, double dt) {
  cholesky::with_order(
      n_, [&](auto order) { rosenbrock2_step_n<decltype(order)::value>(tau, d0, d1, dt); });
}

// N > 0: n known at compile time (its loops unrolled; the same operations in
// the same order as N = 0, so the same bits).
template <int N>
void Plant::rosenbrock2_step_n(const double* tau, const double* d0, const double* d1, double dt) {
  constexpr double kGamma = 1.7071067811865475244;  // 1 + 1/sqrt(2)
  const int n = N > 0 ? N : n_;
  const int dim = 2 * n;  // dim_ of the rigid kinds
  double k1[kMaxDim], k2[kMaxDim], x[kMaxDim], f2[kMaxDim], w[kStride][kStride], b[kMaxJoints];
  if (!start_terms_valid_) rigid_terms(x_, true, &start_terms_);
  const RigidTerms& s0 = start_terms_;
  double force[kMaxJoints];
  rigid_motion(s0, x_, tau, d0, k1, nullptr, force);
  const double gdt = kGamma * dt;
  for (int i = 0; i < n; ++i) {
    for (int l = 0; l < i; ++l) w[i][l] = s0.arm.mass[i][l];
    w[i][i] = s0.arm.mass[i][i] + gdt * s0.slope[i];
  }
  cholesky::factor(w, n);
  // Stage 1: M F_v = M qdd = r.
  for (int i = 0; i < n; ++i) b[i] = force[i];
  cholesky::substitute(w, b, n);
  for (int i = 0; i < n; ++i) {
    k1[n + i] = b[i];
    k1[i] = x_[n + i] + gdt * b[i];
  }
  for (int i = 0; i < dim; ++i) x[i] = x_[i] + dt * k1[i];
  derivative(x, tau, d1, f2, nullptr);
  // Stage 2: F = f(t + dt, x) - 2 k1; its velocity rows times M (symmetric, lower stored).
  double fv[kMaxJoints];
  for (int i = 0; i < n; ++i) fv[i] = f2[n + i] - 2.0 * k1[n + i];
  for (int i = 0; i < n; ++i) {
    double s = 0.0;
    for (int l = 0; l < n; ++l) s += (l <= i ? s0.arm.mass[i][l] : s0.arm.mass[l][i]) * fv[l];
    b[i] = s;
  }
  cholesky::substitute(w, b, n);
  for (int i = 0; i < n; ++i) {
    k2[n + i] = b[i];
    k2[i] = (f2[i] - 2.0 * k1[i]) + gdt * b[i];
  }
  for (int i = 0; i < dim; ++i) x_[i] += dt * (1.5 * k1[i] + 0.5 * k2[i]);
  start_terms_valid_ = false;
}

}  // namespace mrm::sim
