// SPDX-License-Identifier: Apache-2.0
// Arms with alternating joint axes (plant_params.h, JointAxis) against an
// independent computation: the kinetic and potential energy from rotation
// matrices (Eigen's AngleAxis, nothing from chain_dynamics), its polarization
// for the mass matrix, Lagrange's equations by central differences for the
// bias; energy conservation of the plant in free motion; the general path
// against the planar one for parallel axes; a vertical axis sees no gravity;
// the mass matrix is symmetric positive definite; the stiff spring tends to
// the rigid sensor.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "sim_bus/chain_dynamics.h"
#include "sim_bus/plant.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;
const auto kNoContact = [](double, int) { return 0.0; };

// The first n modules of config/chain_6joint.yaml, every axis after the first
// turned 90 degrees from the one before.
PlantParams alternating(int n) {
  const double mass[] = {1.5, 1.2, 1.0, 0.8, 0.6, 0.4};
  const double length[] = {0.2, 0.2, 0.18, 0.15, 0.12, 0.1};
  const double inertia[] = {0.008, 0.006, 0.004, 0.0025, 0.0012, 0.0006};
  PlantParams p;
  p.n = n;
  for (int i = 0; i < n; ++i) {
    JointPlantParams& j = p.joints[i];
    j.link_mass_kg = mass[i];
    j.link_length_m = length[i];
    j.link_com_m = 0.5 * length[i];
    j.link_inertia_kgm2 = inertia[i];
    j.axis = i > 0 ? JointAxis::kPerpendicular : JointAxis::kParallel;
  }
  return p;
}

void no_friction(PlantParams* p) {
  for (int i = 0; i < p->n; ++i) {
    TrueFriction& f = p->joints[i].friction;
    f.bf_nms_per_rad = f.fc_nm = f.fs_nm = f.fq_amplitude_nm = 0.0;
  }
}

// Kinetic energy of links and rotors at q, link velocities qd and
// link-equivalent rotor velocities thd (rotor i: 1/2 Im (gamma thd_i +
// z_i' omega_{i-1})^2), plus the potential energy when `potential`.
double energy(const PlantParams& p, const double* q, const double* qd, const double* thd,
              bool potential) {
  using Eigen::AngleAxisd;
  using Eigen::Matrix3d;
  using Eigen::Vector3d;
  Matrix3d r = Matrix3d::Identity();
  Vector3d o = Vector3d::Zero(), v = Vector3d::Zero(), w = Vector3d::Zero();
  double e = 0.0;
  for (int i = 0; i < p.n; ++i) {
    const JointPlantParams& j = p.joints[i];
    if (i > 0 && j.axis == JointAxis::kPerpendicular) {
      r = r * AngleAxisd(-M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
    }
    const Vector3d z = r.col(2);
    const double spin = j.gear_ratio * thd[i] + z.dot(w);
    e += 0.5 * j.rotor_inertia_kgm2 * spin * spin;
    r = r * AngleAxisd(q[i], Vector3d::UnitZ()).toRotationMatrix();
    w += qd[i] * z;
    const Vector3d x = r.col(0);
    const Vector3d vc = v + w.cross(j.link_com_m * x);
    const double wx = x.dot(w);
    e += 0.5 * j.link_mass_kg * vc.squaredNorm() + 0.5 * j.link_inertia_kgm2 * (w.dot(w) - wx * wx);
    if (potential) e += j.link_mass_kg * p.gravity_m_s2 * (o + j.link_com_m * x).y();
    v += w.cross(j.link_length_m * x);
    o += j.link_length_m * x;
  }
  return e;
}

// Generalized coordinates X: q (rigid, theta = q) or [q; theta] (spring).
struct Coordinates {
  const PlantParams& p;
  bool spring;
  int dim() const { return spring ? 2 * p.n : p.n; }
  double kinetic(const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    return energy(p, x.data(), v.data(), v.data() + (spring ? p.n : 0), false);
  }
  double potential(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dim());
    return energy(p, x.data(), zero.data(), zero.data(), true);
  }
  // The mass matrix by polarization of the kinetic energy (a quadratic form).
  Eigen::MatrixXd mass(const Eigen::VectorXd& x) const {
    const int n = dim();
    Eigen::MatrixXd m(n, n);
    auto t = [&](int a, int b) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
      v[a] += 1.0;
      v[b] += 1.0;
      return kinetic(x, v);
    };
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b)
        m(a, b) = a == b ? 0.5 * t(a, a) : t(a, b) - t(a, a) / 4 - t(b, b) / 4;
    }
    return m;
  }
  // Lagrange: bias = d/dt(M v) at zero acceleration - dT/dx + dV/dx, by
  // central differences.
  Eigen::VectorXd bias(const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    const double eps = 1e-5;
    Eigen::VectorXd b = (mass(x + eps * v) - mass(x - eps * v)) * v / (2 * eps);
    for (int a = 0; a < dim(); ++a) {
      Eigen::VectorXd dx = Eigen::VectorXd::Zero(dim());
      dx[a] = eps;
      b[a] += -(kinetic(x + dx, v) - kinetic(x - dx, v)) / (2 * eps) +
              (potential(x + dx) - potential(x - dx)) / (2 * eps);
    }
    return b;
  }
};

// arm_terms assembled to the coordinates of `c` (as the plant does).
void assembled(const PlantParams& p, bool spring, const Eigen::VectorXd& x,
               const Eigen::VectorXd& v, Eigen::MatrixXd* m, Eigen::VectorXd* b) {
  const int n = p.n;
  ArmTerms t;
  arm_terms(p, x.data(), v.data(), spring ? v.data() + n : nullptr,
            spring ? ArmRotors::kSpring : ArmRotors::kRigid, &t);
  const int dim = spring ? 2 * n : n;
  m->setZero(dim, dim);
  b->setZero(dim);
  for (int i = 0; i < n; ++i) {
    (*b)[i] = t.bias[i];
    for (int k = 0; k < n; ++k) (*m)(i, k) = t.mass[i][k];
    if (!spring) continue;
    const double ig = p.joints[i].rotor_inertia_kgm2 * p.joints[i].gear_ratio;
    (*b)[n + i] = ig * t.spin_accel[i];
    (*m)(n + i, n + i) = ig * p.joints[i].gear_ratio;
    for (int k = 0; k < i; ++k) (*m)(n + i, k) = (*m)(k, n + i) = ig * t.axis_dot[i][k];
  }
}

Eigen::VectorXd random_vector(int n, double scale, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(*rng);
  return v;
}

// Mass matrix and bias of the general path against the energy's, for rigid
// and spring coordinates, at random states with gravity.
TEST(ArmAxes, MassAndBiasMatchLagrangeOfTheEnergy) {
  std::mt19937_64 rng(3);
  for (const int n : {3, 6}) {
    PlantParams p = alternating(n);
    p.joints[2].axis = JointAxis::kParallel;  // a mix: perpendicular, parallel, perpendicular...
    for (const bool spring : {false, true}) {
      const Coordinates c{p, spring};
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd x = random_vector(c.dim(), 3.0, &rng);
        const Eigen::VectorXd v = random_vector(c.dim(), 2.0, &rng);
        Eigen::MatrixXd m;
        Eigen::VectorXd b;
        assembled(p, spring, x, v, &m, &b);
        const Eigen::MatrixXd m_ref = c.mass(x);
        EXPECT_LT((m - m_ref).cwiseAbs().maxCoeff(), 1e-13 * m_ref.cwiseAbs().maxCoeff())
            << "n " << n << " spring " << spring;
        const Eigen::VectorXd b_ref = c.bias(x, v);
        EXPECT_LT((b - b_ref).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + b_ref.cwiseAbs().maxCoeff()))
            << "n " << n << " spring " << spring << "\n"
            << b.transpose() << "\n"
            << b_ref.transpose();
      }
    }
  }
}

// Total energy (links + rotors, + the spring's, + the potential when gravity
// acts) in free motion, no friction or contact; the relative drift over
// `seconds` at the params' substeps.
double drift(PlantParams p, const VecN& q0, const VecN& qd0, double seconds, bool gravity) {
  no_friction(&p);
  if (!gravity) p.gravity_m_s2 = 0.0;
  Plant plant(p);
  plant.reset(q0, qd0);
  auto total = [&] {
    const PlantState& s = plant.state();
    double e = energy(p, s.q.data(), s.qd.data(), s.thetad.data(), gravity);
    if (p.sensor_model == SensorModel::kSpring) {
      for (int i = 0; i < p.n; ++i) {
        const double d = s.theta[i] - s.q[i];
        e += 0.5 * p.spring_stiffness_nm_per_rad * d * d;
      }
    }
    return e;
  };
  const double e0 = total();
  const VecN tau = VecN::Zero(p.n);
  double worst = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / kH)); ++k) {
    plant.advance(tau, kH, k * kH, kNoContact);
    worst = std::fmax(worst, std::fabs(total() - e0) / e0);
  }
  return worst;
}

VecN vec(std::initializer_list<double> v) {
  VecN x(static_cast<int>(v.size()));
  int i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

// Measured, 3 s from |qd| up to 3 rad/s (rotors near 300 rad/s), 1 ms
// periods: 1.5e-14 at 10 substeps (1e-4 s, the default and chain_6joint's),
// 4.4e-15 at 5 (bench_2joint's), 2.8e-14 at 20: rounding, not RK4's
// truncation. Dropping the rotors' dR/dq terms from the bias drifts 1e-2.
// The rotors' gyroscopic moments do no work, so energy cannot see them: the
// Lagrange test above does.
TEST(ArmAxes, EnergyConservedFourJointAlternatingRigid) {
  const PlantParams p = alternating(4);
  EXPECT_LT(drift(p, vec({0.3, -0.5, 0.8, 0.2}), vec({1.5, -2.0, 2.5, -3.0}), 3.0, false), 1e-12);
}

// With gravity (the potential counted): measured 1.2e-14 over 3 s.
TEST(ArmAxes, EnergyConservedFourJointAlternatingRigidGravity) {
  const PlantParams p = alternating(4);
  EXPECT_LT(drift(p, vec({0.3, -0.5, 0.8, 0.2}), vec({1.5, -2.0, 2.5, -3.0}), 3.0, true), 1e-12);
}

// Measured 1.3e-14 over 1 s at 100 substeps.
TEST(ArmAxes, EnergyConservedFourJointAlternatingSpringUndamped) {
  PlantParams p = alternating(4);
  p.sensor_model = SensorModel::kSpring;
  p.spring_damping_ratio = 0.0;
  p.substeps_per_cycle = 100;  // against the ~290 rad/s spring mode, as for the planar bench
  EXPECT_LT(drift(p, vec({0.3, -0.5, 0.8, 0.2}), vec({1.0, -1.5, 1.5, -2.0}), 1.0, false), 1e-12);
}

// All axes parallel: arm_terms (links only, and with the rigid rotors)
// against the planar chain_terms and the constant R, at random states.
TEST(ArmAxes, ParallelAxesGeneralTermsEqualPlanar) {
  std::mt19937_64 rng(9);
  for (const int n : {2, 6}) {
    PlantParams p = alternating(n);
    for (int i = 0; i < n; ++i) p.joints[i].axis = JointAxis::kParallel;
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = random_vector(n, 3.0, &rng), qd = random_vector(n, 2.0, &rng);
      double mass[kMaxJoints][kMaxJoints], bias[kMaxJoints];
      chain_terms(p, q.data(), qd.data(), mass, bias);
      ArmTerms links, rigid;
      arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kNone, &links);
      arm_terms(p, q.data(), qd.data(), nullptr, ArmRotors::kRigid, &rigid);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(links.bias[i], bias[i], 1e-13 * (1.0 + std::fabs(bias[i])));
        EXPECT_NEAR(links.spin_accel[i], 0.0, 1e-15);
        // The constant R adds no velocity products.
        EXPECT_NEAR(rigid.bias[i], bias[i], 1e-13 * (1.0 + std::fabs(bias[i])));
        for (int k = 0; k < n; ++k) {
          EXPECT_NEAR(links.mass[i][k], mass[i][k], 1e-14 * (1.0 + std::fabs(mass[i][k])));
          // R = sum_j Im a_j a_j', a_j = gamma_j e_j + sum_{l<j} e_l.
          double r = 0.0;
          for (int j = std::max(i, k); j < n; ++j) {
            const JointPlantParams& m = p.joints[j];
            r += m.rotor_inertia_kgm2 * (i == j ? m.gear_ratio : 1.0) *
                 (k == j ? m.gear_ratio : 1.0);
          }
          EXPECT_NEAR(rigid.mass[i][k], mass[i][k] + r, 1e-14 * (1.0 + std::fabs(mass[i][k] + r)));
          if (k < i) {
            EXPECT_NEAR(rigid.axis_dot[i][k], 1.0, 1e-15);
          }
        }
      }
    }
  }
}

// The same through the plant: Plant::Dynamics::kGeneral against the fast
// paths (the 2-joint closed form, the n-joint planar form, the spring's),
// with friction, gravity and contact (modes A and B): the sensor torque at
// random states, and the state after 0.5 s of motion.
TEST(ArmAxes, ParallelAxesGeneralPlantEqualsPlanar) {
  std::mt19937_64 rng(13);
  for (const int n : {2, 6}) {
    for (const bool spring : {false, true}) {
      for (const DisturbanceMode mode : {DisturbanceMode::kA, DisturbanceMode::kB}) {
        PlantParams p = alternating(n);
        for (int i = 0; i < n; ++i) p.joints[i].axis = JointAxis::kParallel;
        p.disturbance_mode = mode;
        if (spring) {
          p.sensor_model = SensorModel::kSpring;
          p.substeps_per_cycle = 100;
        }
        Plant fast(p), general(p, Plant::Dynamics::kGeneral);
        for (int trial = 0; trial < 20; ++trial) {
          const Eigen::VectorXd q = random_vector(n, 3.0, &rng), qd = random_vector(n, 1.0, &rng);
          const Eigen::VectorXd tau = random_vector(n, 0.3, &rng), d = random_vector(n, 1.0, &rng);
          fast.reset(q, qd);
          general.reset(q, qd);
          fast.resample_sensor(tau, d);
          general.resample_sensor(tau, d);
          for (int i = 0; i < n; ++i) {
            const double s = fast.sensor_torque()[i];
            EXPECT_NEAR(general.sensor_torque()[i], s, 1e-12 * (1.0 + std::fabs(s)));
          }
        }
        const VecN q0 = random_vector(n, 1.0, &rng), qd0 = random_vector(n, 0.5, &rng);
        fast.reset(q0, qd0);
        general.reset(q0, qd0);
        auto contact = [](double t, int i) { return 0.3 * std::sin(7.0 * t + i); };
        for (int k = 0; k < 500; ++k) {
          const VecN tau = VecN::Constant(n, 0.02 * std::sin(k * 0.01));
          fast.advance(tau, kH, k * kH, contact);
          general.advance(tau, kH, k * kH, contact);
        }
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(general.state().q[i], fast.state().q[i], 1e-9) << n << spring;
          EXPECT_NEAR(general.state().qd[i], fast.state().qd[i], 1e-9) << n << spring;
          EXPECT_NEAR(general.sensor_torque()[i], fast.sensor_torque()[i], 1e-9) << n << spring;
        }
      }
    }
  }
}

// Joint 2 turned 90 degrees: with link 1 horizontal (q1 = 0) its axis is
// vertical (+y), so gravity gives it no torque whatever the outer joints do;
// joint 1 still carries the whole arm's moment. Held by the motors, the arm
// stays put and the sensors read exactly that.
TEST(ArmAxes, VerticalAxisSeesNoGravity) {
  PlantParams p = alternating(4);
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = random_vector(4, 3.0, &rng);
    q[0] = 0.0;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
    ArmTerms t;
    arm_terms(p, q.data(), zero.data(), nullptr, ArmRotors::kRigid, &t);
    EXPECT_NEAR(t.bias[1], 0.0, 1e-15);
    const Coordinates c{p, false};
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(4);
    dq[0] = 1e-6;
    const double dv = (c.potential(q + dq) - c.potential(q - dq)) / 2e-6;
    EXPECT_NEAR(t.bias[0], dv, 1e-7);
  }
  no_friction(&p);
  const VecN q0 = vec({0.0, 0.7, -0.4, 1.1});
  ArmTerms t;
  const double zero[4] = {0.0, 0.0, 0.0, 0.0};
  arm_terms(p, q0.data(), zero, nullptr, ArmRotors::kRigid, &t);
  VecN hold(4);
  for (int i = 0; i < 4; ++i) hold[i] = t.bias[i] / p.joints[i].gear_ratio;
  Plant plant(p);
  plant.reset(q0, VecN::Zero(4));
  for (int k = 0; k < 100; ++k) plant.advance(hold, kH, k * kH, kNoContact);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(plant.state().q[i], q0[i], 1e-12);
    EXPECT_NEAR(plant.sensor_torque()[i], t.bias[i], 1e-9);
  }
  EXPECT_NEAR(plant.sensor_torque()[1], 0.0, 1e-12);
}

// The whole mass matrix the plant solves (rigid: M_L + R(q); spring: the 2n
// [q; theta] matrix) is symmetric positive definite across random q.
TEST(ArmAxes, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937_64 rng(19);
  const PlantParams p = alternating(6);
  for (const bool spring : {false, true}) {
    const int dim = spring ? 12 : 6;
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd x = random_vector(dim, 3.0, &rng), v = random_vector(dim, 1.0, &rng);
      Eigen::MatrixXd m;
      Eigen::VectorXd b;
      assembled(p, spring, x, v, &m, &b);
      EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-15);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6);
    }
  }
}

// Spring sensor of stiffness k against the rigid one on the alternating arm:
// q and the sensor torque after 0.2 s of constant torques from rest. The
// rigid sensor torque (the rotor's spin equation) is what the stiff spring
// carries.
double spring_gap_torque(double stiffness, double* q_gap) {
  PlantParams rigid = alternating(4);
  rigid.substeps_per_cycle = 200;
  PlantParams spring = rigid;
  spring.sensor_model = SensorModel::kSpring;
  spring.spring_stiffness_nm_per_rad = stiffness;
  spring.spring_damping_ratio = 0.7;
  Plant a(rigid), b(spring);
  const VecN q0 = vec({0.2, -0.3, 0.5, 0.4}), tau = vec({0.12, 0.03, -0.02, 0.01});
  a.reset(q0, VecN::Zero(4));
  b.reset(q0, VecN::Zero(4));
  for (int k = 0; k < 200; ++k) {
    a.advance(tau, kH, k * kH, kNoContact);
    b.advance(tau, kH, k * kH, kNoContact);
  }
  double torque = 0.0;
  *q_gap = 0.0;
  for (int i = 0; i < 4; ++i) {
    *q_gap = std::fmax(*q_gap, std::fabs(a.state().q[i] - b.state().q[i]));
    torque = std::fmax(torque, std::fabs(a.sensor_torque()[i] - b.sensor_torque()[i]));
  }
  return torque;
}

TEST(ArmAxes, StiffSpringTendsToRigid) {
  double soft_q, stiff_q;
  const double soft = spring_gap_torque(1e5, &soft_q), stiff = spring_gap_torque(1e7, &stiff_q);
  // Measured: q 1.44e-4 -> 1.46e-6 rad, torque 3.27e-4 -> 3.30e-6 Nm: the gap
  // goes as 1/k, to the rigid model.
  EXPECT_LT(stiff_q, 0.02 * soft_q);
  EXPECT_LT(stiff_q, 1e-5);
  EXPECT_LT(stiff, 0.02 * soft);
  EXPECT_LT(stiff, 1e-4);
}

}  // namespace
}  // namespace mrm::sim
