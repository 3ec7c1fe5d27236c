#include "sim_bus/plant.h"

#include <cmath>

#include "firmware/control/elementary.h"

namespace mrm::sim {

namespace plant_math {

// The kernels are the firmware's (firmware/control/elementary.h); out of the
// plant's range these go to libm as they always did.
double exp(double x) {
  if (!(std::fabs(x) <= 700.0)) return std::exp(x);
  return control::elementary::exp(x);
}

double expm1(double x) {
  if (!(std::fabs(x) <= 700.0)) return std::expm1(x);
  return control::elementary::expm1(x);
}

double tanh(double x) {
  const double a = std::fabs(x);
  if (!(a < 22.0)) return a == a ? std::copysign(1.0, x) : x;  // tanh(22) == 1 in double
  const double t = plant_math::expm1(2.0 * a);
  return std::copysign(t / (t + 2.0), x);
}

void sincos(double x, double* s, double* c) {
  if (!(std::fabs(x) <= 100.0)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  control::elementary::sincos(x, s, c);
}

double sin(double x) {
  if (!(std::fabs(x) <= 100.0)) return std::sin(x);
  return control::elementary::sin(x);
}

}  // namespace plant_math

namespace {

constexpr int kStride = 2 * kMaxJoints;

// The Cholesky loops are written once, for an order N fixed at compile time
// (N > 0, so that the compiler unrolls them: a 6-joint chain factors ~7 times a
// cycle) or given at run time (N = 0). Each sum runs in the same order either
// way, so the bits do not depend on which one ran.

// Factors a symmetric positive-definite A in place: the lower triangle becomes L, A = L L^T.
template <int N>
void cholesky_factor_loops(double (*a)[kStride], int order) {
  const int n = N > 0 ? N : order;
#pragma GCC unroll 8
  for (int j = 0; j < n; ++j) {
    double d = a[j][j];
#pragma GCC unroll 8
    for (int k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    const double ljj = std::sqrt(d);
    a[j][j] = ljj;
    const double inv = 1.0 / ljj;
#pragma GCC unroll 8
    for (int i = j + 1; i < n; ++i) {
      double s = a[i][j];
#pragma GCC unroll 8
      for (int k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
      a[i][j] = s * inv;
    }
  }
}

// Solves L L^T x = b in place (b becomes x) with the factor of cholesky_factor.
template <int N>
void cholesky_substitute_loops(const double (*a)[kStride], double* b, int order) {
  const int n = N > 0 ? N : order;
#pragma GCC unroll 8
  for (int i = 0; i < n; ++i) {  // L y = b
    double s = b[i];
#pragma GCC unroll 8
    for (int k = 0; k < i; ++k) s -= a[i][k] * b[k];
    b[i] = s / a[i][i];
  }
#pragma GCC unroll 8
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    double s = b[i];
#pragma GCC unroll 8
    for (int k = i + 1; k < n; ++k) s -= a[k][i] * b[k];
    b[i] = s / a[i][i];
  }
}

void cholesky_factor(double (*a)[kStride], int n) {
  switch (n) {
    case 3:
      return cholesky_factor_loops<3>(a, n);
    case 4:
      return cholesky_factor_loops<4>(a, n);
    case 5:
      return cholesky_factor_loops<5>(a, n);
    case 6:
      return cholesky_factor_loops<6>(a, n);
    case 7:
      return cholesky_factor_loops<7>(a, n);
    default:
      return cholesky_factor_loops<0>(a, n);
  }
}

void cholesky_substitute(const double (*a)[kStride], double* b, int n) {
  switch (n) {
    case 3:
      return cholesky_substitute_loops<3>(a, b, n);
    case 4:
      return cholesky_substitute_loops<4>(a, b, n);
    case 5:
      return cholesky_substitute_loops<5>(a, b, n);
    case 6:
      return cholesky_substitute_loops<6>(a, b, n);
    case 7:
      return cholesky_substitute_loops<7>(a, b, n);
    default:
      return cholesky_substitute_loops<0>(a, b, n);
  }
}

// Solves A x = b in place for a symmetric positive-definite A (lower triangle
// used and overwritten by the Cholesky factor L, A = L L^T); b becomes x.
void cholesky_solve(double (*a)[kStride], double* b, int n) {
  cholesky_factor(a, n);
  cholesky_substitute(a, b, n);
}

}  // namespace

Plant::Plant(const PlantParams& p, Dynamics dynamics)
    : p_(p), n_(p.n), general_(dynamics == Dynamics::kGeneral || !all_axes_parallel(p)) {
  const int n = n_;
  mode_b_ = p.disturbance_mode == DisturbanceMode::kB;
  // The spring's stiffness is not in ROS2's matrix: the spring model always takes RK4.
  rosenbrock_ = p.integrator == PlantParams::Integrator::kRosenbrock2 &&
                p.sensor_model != SensorModel::kSpring;
  if (p.sensor_model == SensorModel::kSpring) {
    kind_ = Kind::kSpring;
  } else {
    kind_ = (n == 2 && !general_) ? Kind::kRigid2 : Kind::kRigidN;
  }
  dim_ = (kind_ == Kind::kSpring) ? 4 * n : 2 * n;
  for (auto& row : rotor_) {
    for (double& v : row) v = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    const JointPlantParams& j = p.joints[i];
    gear_[i] = j.gear_ratio;
    rotor_im_[i] = j.rotor_inertia_kgm2;
    const double rotor = j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio;
    spring_damping_[i] =
        2.0 * p.spring_damping_ratio * std::sqrt(p.spring_stiffness_nm_per_rad * rotor);
    const double im = j.rotor_inertia_kgm2, g = j.gear_ratio;
    if (general_) continue;  // R(q) comes with arm_terms
    if (kind_ == Kind::kSpring) {
      // Rotor i spins at gamma_i thetad_i + sum_{j<i} qd_j: [q; theta] coordinates.
      for (int a = 0; a < i; ++a) {
        for (int b = 0; b < i; ++b) rotor_[a][b] += im;
        rotor_[a][n + i] += im * g;
        rotor_[n + i][a] += im * g;
      }
      rotor_[n + i][n + i] += im * g * g;
    } else {
      // theta = q: R = sum_i Im a_i a_i^T, a_i = gamma_i e_i + sum_{j<i} e_j.
      for (int a = 0; a <= i; ++a) {
        const double ca = (a == i) ? g : 1.0;
        for (int b = 0; b <= i; ++b) {
          const double cb = (b == i) ? g : 1.0;
          rotor_[a][b] += im * ca * cb;
        }
      }
    }
  }
  if (kind_ == Kind::kRigid2) {
    const JointPlantParams& a = p.joints[0];
    const JointPlantParams& b = p.joints[1];
    const double m2lc2sq = b.link_mass_kg * b.link_com_m * b.link_com_m;
    k1_ = b.link_mass_kg * a.link_length_m * b.link_com_m;
    k0_ = a.link_inertia_kgm2 + a.link_mass_kg * a.link_com_m * a.link_com_m + b.link_inertia_kgm2 +
          b.link_mass_kg * a.link_length_m * a.link_length_m + m2lc2sq + rotor_[0][0];
    k2_ = b.link_inertia_kgm2 + m2lc2sq + rotor_[0][1];
    k3_ = b.link_inertia_kgm2 + m2lc2sq + rotor_[1][1];
    g1_ = p.gravity_m_s2 * (a.link_mass_kg * a.link_com_m + b.link_mass_kg * a.link_length_m);
    g2_ = p.gravity_m_s2 * b.link_mass_kg * b.link_com_m;
  }
  VecN zero = VecN::Zero(n);
  reset(zero, zero);
}

void Plant::reset(const VecN& q0, const VecN& qd0) {
  const int n = n_;
  start_terms_valid_ = false;
  for (int i = 0; i < n; ++i) {
    x_[i] = q0[i];
    x_[n + i] = qd0[i];
    if (kind_ == Kind::kSpring) {
      x_[2 * n + i] = q0[i];
      x_[3 * n + i] = qd0[i];
    }
  }
  s_.q.resize(n);
  s_.qd.resize(n);
  s_.theta.resize(n);
  s_.thetad.resize(n);
  publish();
  tau_sensor_.setZero(n);
}

void Plant::publish() {
  const int n = n_;
  const int rotor = (kind_ == Kind::kSpring) ? 2 * n : 0;  // theta = q when rigid
  for (int i = 0; i < n; ++i) {
    s_.q[i] = x_[i];
    s_.qd[i] = x_[n + i];
    s_.theta[i] = x_[rotor + i];
    s_.thetad[i] = x_[rotor + n + i];
  }
}

double Plant::friction(const TrueFriction& f, double v, double q) {
  return f.bf_nms_per_rad * v +
         (f.fc_nm + f.fs_nm * plant_math::exp(-f.ftau_s2_per_rad2 * v * v)) *
             plant_math::tanh(v / f.stiction_v_rad_s) +
         f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q);
}

double Plant::friction(const TrueFriction& f, double v, double q, double* slope) {
  const double e = plant_math::exp(-f.ftau_s2_per_rad2 * v * v);
  const double t = plant_math::tanh(v / f.stiction_v_rad_s);
  const double level = f.fc_nm + f.fs_nm * e;
  *slope = f.bf_nms_per_rad + level * (1.0 - t * t) / f.stiction_v_rad_s -
           2.0 * f.ftau_s2_per_rad2 * v * f.fs_nm * e * t;
  return f.bf_nms_per_rad * v + level * t +
         f.fq_amplitude_nm * plant_math::sin(f.fq_wavenumber * q);
}

void Plant::resample_sensor(const VecN& tau, const VecN& dist) {
  double u[kMaxJoints], d[kMaxJoints], dx[kMaxDim];
  for (int i = 0; i < n_; ++i) {
    u[i] = tau[i];
    d[i] = dist[i];
  }
  tau_sensor_.resize(n_);
  derivative(x_, u, d, dx, tau_sensor_.data());
}

void Plant::finish_advance(const double* tau, const double* dist_end) {
  double dx[kMaxDim];
  if (rosenbrock_) {  // a rigid kind: keep the terms for the next step, which starts here
    rigid_terms(x_, true, &start_terms_);
    start_terms_valid_ = true;
    rigid_motion(start_terms_, x_, tau, dist_end, dx, tau_sensor_.data());
  } else {
    derivative(x_, tau, dist_end, dx, tau_sensor_.data());
  }
  publish();
}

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
  constexpr double kGamma = 1.7071067811865475244;  // 1 + 1/sqrt(2)
  const int n = n_;
  const int dim = dim_;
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
  cholesky_factor(w, n);
  // Stage 1: M F_v = M qdd = r.
  for (int i = 0; i < n; ++i) b[i] = force[i];
  cholesky_substitute(w, b, n);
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
  cholesky_substitute(w, b, n);
  for (int i = 0; i < n; ++i) {
    k2[n + i] = b[i];
    k2[i] = (f2[i] - 2.0 * k1[i]) + gdt * b[i];
  }
  for (int i = 0; i < dim; ++i) x_[i] += dt * (1.5 * k1[i] + 0.5 * k2[i]);
  start_terms_valid_ = false;
}

void Plant::derivative(const double* x, const double* tau, const double* dist, double* dx,
                       double* tau_sensor) const {
  switch (kind_) {
    case Kind::kRigid2:
    case Kind::kRigidN: {
      RigidTerms t;
      rigid_terms(x, false, &t);
      rigid_motion(t, x, tau, dist, dx, tau_sensor);
      return;
    }
    case Kind::kSpring:
      derivative_spring(x, tau, dist, dx, tau_sensor);
      return;
  }
}

// x = [q, qd] (theta = q). The 2-joint bench in closed form (the same
// equations as chain_terms plus the rotors' R for n = 2), other n by
// chain_terms (+ R) or arm_terms.
void Plant::rigid_terms(const double* x, bool with_slope, RigidTerms* t) const {
  const int n = n_;
  const double* q = x;
  const double* qd = x + n;
  if (kind_ == Kind::kRigid2) {
    double s1, c1, s2, c2;
    plant_math::sincos(q[0], &s1, &c1);
    plant_math::sincos(q[1], &s2, &c2);
    const double c12 = c1 * c2 - s1 * s2;
    const double v1 = qd[0], v2 = qd[1];
    const double hs = k1_ * s2;
    t->arm.mass[0][0] = k0_ + 2.0 * k1_ * c2;
    t->arm.mass[1][0] = k2_ + k1_ * c2;
    t->arm.mass[1][1] = k3_;
    t->arm.bias[0] = -hs * (2.0 * v1 * v2 + v2 * v2) + g1_ * c1 + g2_ * c12;
    t->arm.bias[1] = hs * v1 * v1 + g2_ * c12;
  } else {
    if (general_) {  // mass with R(q), bias with the rotors
      arm_terms(p_, q, qd, nullptr, ArmRotors::kRigid, &t->arm);
    } else {
      chain_terms(p_, q, qd, t->arm.mass, t->arm.bias);
    }
    for (int i = 0; i < n; ++i) {
      for (int l = 0; l <= i; ++l) t->arm.mass[i][l] += rotor_[i][l];  // 0 when general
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
  cholesky_solve(m, rhs, n);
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
  cholesky_solve(m, rhs, 2 * n);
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
