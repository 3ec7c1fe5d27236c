// SPDX-License-Identifier: Apache-2.0
// The simulated manipulator: links (chain_dynamics), a rotor behind a
// reduction per joint with the rotor coupling (IDC), true Stribeck friction at
// the rotor, and a joint torque sensor that is either rigid (the paper's
// Assumption 1: theta = q, the sensor torque is algebraic) or a stiff spring.
// Kinetic energy  1/2 qd' M_L(q) qd + sum 1/2 Im (gamma thd_i + z_i' omega_{i-1})^2
// (omega_{i-1}: link i-1's angular velocity, z_i joint i's axis; for parallel
// axes z_i' omega_{i-1} = sum_{j<i} qd_j) gives the paper's eq. (1) by
// Lagrange's equations. The sensor torque of joint i is the torque the sensor
// passes from the gear output to link i: gamma (tau - f - d_B) - Im gamma
// ds_i/dt (rigid; the rotor's spin equation) or the spring's k, d terms. RK4,
// or the Rosenbrock-W method ROS2 (PlantParams::integrator),
// with the motor torque held over the control period (zero-order hold of the
// amplifier).
//
// Why ROS2: the true friction's tanh(v / v_s) has a slope (fc + fs) / v_s at
// v = 0 that makes the velocity equation stiff (|lambda| ~ 1e4 1/s on the
// bench): RK4 needs >= 5 steps per 1 ms period to stay stable there. ROS2
// (Verwer et al., SIAM J. Sci. Comput. 20 (1999) 1456: gamma = 1 + 1/sqrt 2,
// (I - gamma dt A) k1 = f(t, y), (I - gamma dt A) k2 = f(t + dt, y + dt k1) - 2 k1,
// y += dt (3/2 k1 + 1/2 k2)) is second order for any matrix A and L-stable for
// the exact one. A here is the friction part of the Jacobian, d qdd / d qd =
// -M^-1 diag(gamma_i max(0, f_i'(v_i))): the stiff, dissipative part (with the
// spring sensor also the spring, linear in the deflection: plant_spring.cc). The
// physics (friction, dynamics, sensor) is the same function f as RK4's; only
// the integration differs, checked against RK4 by tests/sim_bus.
//
// The inner loop works on plain arrays (no Eigen temporaries, no heap). With
// all axes parallel (the planar chain) the rotor inertia matrix R is constant
// and built once, the 2-joint rigid bench has a closed-form 2x2 path, other n
// use chain_terms and a hand-rolled Cholesky. With other axes (plant_params.h,
// JointAxis) the general path, arm_terms (CRBA + RNEA with the rotors as
// bodies), gives M(q) with R(q) and the rotors' velocity products. The
// human-contact torque is evaluated once per distinct time of a substep.
//
// Where it is: plant.cc (setup, state, the sensor at a period's end),
// plant_integrators.cc (RK4, ROS2), plant_rigid.cc and plant_spring.cc (the two
// sensor models' f), plant_friction.cc, cholesky.h (the solves), plant_math.h.
#pragma once

#include "sim_bus/chain_dynamics.h"
#include "sim_bus/plant_math.h"
#include "sim_bus/plant_params.h"

namespace mrm::sim {

struct PlantState {
  VecN q, qd;          // link angles and velocities
  VecN theta, thetad;  // link-equivalent rotor angles (spring model only; = q when rigid)
};

class Plant {
 public:
  // kAuto: the planar fast path when all axes are parallel, else the general
  // one. kGeneral: the general path always (tests, benchmarks).
  enum class Dynamics { kAuto, kGeneral };
  explicit Plant(const PlantParams& p, Dynamics dynamics = Dynamics::kAuto);
  void reset(const VecN& q0, const VecN& qd0);
  // Advances one control period h with motor torques tau (motor side, held) and
  // the human-contact torque given by disturbance(t, i) (link side in mode A,
  // motor side in mode B).
  template <typename Disturbance>
  void advance(const VecN& tau, double h, double t0, const Disturbance& disturbance);
  // True joint-torque-sensor torque (link side) at the current state, under
  // the torque held over the last interval.
  const VecN& sensor_torque() const { return tau_sensor_; }
  // Recomputes the sensor torque at the current state for a held torque.
  void resample_sensor(const VecN& tau, const VecN& dist);
  const PlantState& state() const { return s_; }
  const PlantParams& params() const { return p_; }
  // True friction (motor side) at link-equivalent rotor velocity v, angle q.
  static double friction(const TrueFriction& f, double v, double q);
  // The same friction and *slope = df/dv (the velocity terms' derivative).
  static double friction(const TrueFriction& f, double v, double q, double* slope);
  // Sets every joint's friction scale to the drift's at time t (plant_friction.cc).
  void drift_friction(double t);

 private:
  static constexpr int kMaxDim = 4 * kMaxJoints;  // [q, qd, theta, thetad]
  enum class Kind { kRigid2, kRigidN, kSpring };
  // What the rigid kinds' derivative takes from the state alone, not from the
  // torque or the disturbance: M = M_L + R (arm.mass, lower triangle), the bias,
  // the general path's rotor couplings, each joint's friction and (with_slope)
  // its slope times its gear, d(gamma f)/dv >= 0 (the stiff part of ROS2's
  // Jacobian). Under ROS2, finish_advance computes them at x_ for the sensor,
  // and the next ROS2 step starts from that same x_: it takes them from
  // start_terms_ instead of computing them again (the same operations on the
  // same bits, so no figure moves).
  struct RigidTerms {
    ArmTerms arm;
    double friction[kMaxJoints];
    double slope[kMaxJoints];
  };
  // One RK4 step of length dt from x_, the disturbance at its start, middle
  // and end.
  void rk4_step(const double* tau, const double* d0, const double* dm, const double* d1, double dt);
  // One ROS2 step of length dt from x_ (rigid kinds), the disturbance at its start and end.
  void rosenbrock2_step(const double* tau, const double* d0, const double* d1, double dt);
  template <int N>
  void rosenbrock2_step_n(const double* tau, const double* d0, const double* d1, double dt);
  // dx = f(x); when tau_sensor is not null also the sensor torque.
  void derivative(const double* x, const double* tau, const double* dist, double* dx,
                  double* tau_sensor) const;
  // The RigidTerms at x (rigid kinds): the 2-joint closed form or chain_terms /
  // arm_terms, and the friction.
  void rigid_terms(const double* x, bool with_slope, RigidTerms* t) const;
  // The planar 2-joint closed form: M (lower) and bias at q, qd, with the
  // constants k0_..g2_ (the rotors' R in them for kRigid2, links only for the spring).
  // Inline: the rigid bench calls it three times a cycle.
  void link_terms2(const double* q, const double* qd, ArmTerms* t) const {
    double s1, c1, s2, c2;
    plant_math::sincos(q[0], &s1, &c1);
    plant_math::sincos(q[1], &s2, &c2);
    const double c12 = c1 * c2 - s1 * s2;
    const double v1 = qd[0], v2 = qd[1];
    const double hs = k1_ * s2;
    t->mass[0][0] = k0_ + 2.0 * k1_ * c2;
    t->mass[1][0] = k2_ + k1_ * c2;
    t->mass[1][1] = k3_;
    t->bias[0] = -hs * (2.0 * v1 * v2 + v2 * v2) + g1_ * c1 + g2_ * c12;
    t->bias[1] = hs * v1 * v1 + g2_ * c12;
  }
  // The rigid kinds' dx = f(x) from the terms at x. force (not null): the
  // generalized force r = M qdd instead of the accelerations. The ROS2 step
  // solves with its own matrix (M + gamma dt D), so dx's velocity rows are left
  // unwritten, as is tau_sensor (pass null): a solve with M alone would be
  // thrown away.
  void rigid_motion(const RigidTerms& t, const double* x, const double* tau, const double* dist,
                    double* dx, double* tau_sensor, double* force = nullptr) const;
  void derivative_spring(const double* x, const double* tau, const double* dist, double* dx,
                         double* tau_sensor) const;
  // The spring model's M [qdd; thetadd] = rhs at x (M's lower triangle, row
  // stride 2 kMaxJoints), its spring torques ts and, when slope is not null,
  // each rotor friction's gear times max(0, df/dv).
  void spring_system(const double* x, const double* tau, const double* dist,
                     double (*m)[2 * kMaxJoints], double* rhs, double* ts, double* slope) const;
  // Joint i's spring torque at x (spring model): k (theta - q) + c (thetad - qd).
  double spring_torque(int i, const double* x) const {
    const int n = n_;
    return p_.spring_stiffness_nm_per_rad * (x[2 * n + i] - x[i]) +
           spring_damping_[i] * (x[3 * n + i] - x[n + i]);
  }
  // One ROS2 step of the spring model (plant_spring.cc).
  void rosenbrock2_spring_step(const double* tau, const double* d0, const double* d1, double dt);
  template <int N>  // n = N known at compile time (N > 0), else n_
  void rosenbrock2_spring_step_n(const double* tau, const double* d0, const double* d1, double dt);
  void finish_advance(const double* tau, const double* dist_end);
  void publish();  // x_ -> s_

  PlantParams p_;
  Kind kind_;
  int n_;
  bool general_;  // arm_terms instead of the planar forms
  int dim_;       // 2n (rigid) or 4n (spring)
  bool mode_b_;
  bool rosenbrock_;  // PlantParams::Integrator::kRosenbrock2
  double x_[kMaxDim];
  RigidTerms start_terms_;          // at x_, when start_terms_valid_
  bool start_terms_valid_ = false;  // with slopes; reset by every change of x_
  PlantState s_;
  VecN tau_sensor_;
  double gear_[kMaxJoints], rotor_im_[kMaxJoints], spring_damping_[kMaxJoints];
  // Rotor inertia R = sum_i Im a_i a_i^T, a_i = gamma_i e_i + sum_{j<i} e_j,
  // in link coordinates (rigid) or the constant part of the [q; theta] mass
  // matrix (spring; row stride 2 kMaxJoints). Parallel axes only: 0 when general_.
  double rotor_[2 * kMaxJoints][2 * kMaxJoints];
  // Closed-form 2-joint terms (planar): M = [k0 + 2 k1 c2, k2 + k1 c2; k2 + k1 c2, k3],
  // gravity g1 c1 + g2 c12 (joint 1) and g2 c12 (joint 2); R in k0, k2, k3 when rigid.
  double k0_ = 0.0, k1_ = 0.0, k2_ = 0.0, k3_ = 0.0, g1_ = 0.0, g2_ = 0.0;
};

template <typename Disturbance>
void Plant::advance(const VecN& tau, double h, double t0, const Disturbance& disturbance) {
  const int n = n_;
  const int steps = p_.substeps_per_cycle;
  const double dt = h / steps;
  drift_friction(t0);
  double u[kMaxJoints], d0[kMaxJoints], dm[kMaxJoints], d1[kMaxJoints];
  for (int i = 0; i < n; ++i) {
    u[i] = tau[i];
    d0[i] = disturbance(t0, i);
  }
  for (int step = 0; step < steps; ++step) {
    const double t = t0 + step * dt;
    // The end of the last substep is the end of the period exactly.
    const double t_end = (step + 1 == steps) ? t0 + h : t + dt;
    for (int i = 0; i < n; ++i) d1[i] = disturbance(t_end, i);
    if (rosenbrock_) {
      if (kind_ == Kind::kSpring) {
        rosenbrock2_spring_step(u, d0, d1, dt);
      } else {
        rosenbrock2_step(u, d0, d1, dt);
      }
    } else {
      for (int i = 0; i < n; ++i) dm[i] = disturbance(t + 0.5 * dt, i);
      rk4_step(u, d0, dm, d1, dt);
    }
    for (int i = 0; i < n; ++i) d0[i] = d1[i];  // the next substep starts here
  }
  if (steps <= 0) {
    for (int i = 0; i < n; ++i) d0[i] = disturbance(t0 + h, i);
  }
  // Sample the sensor at the end of the interval under the held torque.
  finish_advance(u, d0);
}

}  // namespace mrm::sim
